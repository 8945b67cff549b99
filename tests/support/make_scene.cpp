// graspd-testscene: writes a test frame (depth.png, camera.json, mask.png) of a named scene.
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "graspd/formats/files.hpp"
#include "graspd/testing/scenes.hpp"

int main(int argc, char** argv) {
  CLI::App app{"graspd-testscene: renders a named test scene (exact ray casting, no noise) and writes\n"
               "depth.png (16-bit mm), camera.json and mask.png (instance ids) into a folder."};
  std::string scene_name = "box", out_dir;
  graspd::testing::View view;
  double yaw_deg = 20;
  app.add_option("--scene", scene_name, "box, cylinder, wide-box or empty")->check(CLI::IsMember({"box", "cylinder", "wide-box", "empty"}));
  app.add_option("--out", out_dir, "output folder (created where missing)")->required();
  app.add_option("--distance", view.distance, "camera distance to the object [m]");
  double phi_deg = 50, theta_deg = 34;
  app.add_option("--phi", phi_deg, "camera polar angle from the vertical [deg]");
  app.add_option("--theta", theta_deg, "camera azimuth [deg]");
  app.add_option("--yaw", yaw_deg, "object yaw [deg]");
  CLI11_PARSE(app, argc, argv);
  if (const auto made = graspd::formats::make_output_dir(out_dir); !made) {
    std::cerr << "graspd-testscene: " << made.error() << "\n";
    return 1;
  }
  view.phi = phi_deg * M_PI / 180;
  view.theta = theta_deg * M_PI / 180;
  graspd::testing::Rendering r;
  const auto req = graspd::testing::make_request(graspd::testing::named_scene(scene_name, yaw_deg * M_PI / 180), view, &r);
  const std::string depth = out_dir + "/depth.png", camera = out_dir + "/camera.json", mask = out_dir + "/mask.png";
  if (!cv::imwrite(depth, req.depth) || !cv::imwrite(mask, r.mask)) {
    std::cerr << "graspd-testscene: cannot write into " << out_dir << "\n";
    return 1;
  }
  std::ofstream camera_out(camera);
  camera_out << graspd::formats::camera_to_json(req.camera).dump(2) << "\n";
  if (!camera_out) {
    std::cerr << "graspd-testscene: cannot write " << camera << "\n";
    return 1;
  }
  std::cout << "wrote " << depth << ", " << camera << ", " << mask << "\n";
  return 0;
}
