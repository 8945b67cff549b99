// graspd-sim: simulation tools. `render` writes a generated frame any client can send to graspd.
#include <filesystem>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "graspd/common/runtime.hpp"
#include "graspd/formats/files.hpp"
#include "graspd/sim/depth_noise.hpp"
#include "graspd/sim/episode.hpp"
#include "graspd/sim/tabletop.hpp"

int main(int argc, char** argv) {
  CLI::App app{"graspd-sim: graspd's simulation tools."};
  app.set_version_flag("--version", std::string("graspd ") + graspd::version());
  app.require_subcommand(1);
  auto* render = app.add_subcommand(
      "render", "render a generated scene: depth.png (16-bit mm), camera.json, mask.png (instance ids)");
  std::string scene = "tabletop", out_dir;
  int objects = 5;
  uint64_t seed = 1;
  bool no_noise = false;
  double distance = 0.6, phi_deg = 60;
  render->add_option("--scene", scene, "tabletop (thesis §4.4.1) or domestic (furniture, robot-held camera, §5.2)")
      ->check(CLI::IsMember({"tabletop", "domestic"}));
  render->add_option("--objects", objects, "tabletop: objects in the 30 x 30 cm workspace")->check(CLI::Range(1, 20));
  render->add_option("--seed", seed, "scene, camera and noise are deterministic per seed");
  render->add_option("--out", out_dir, "output folder (created)")->required();
  render->add_option("--distance", distance, "camera distance to the workspace centre [m] (thesis: 0.6)");
  render->add_option("--phi", phi_deg, "camera polar angle from the vertical [deg] (thesis: 60)");
  render->add_flag("--no-noise", no_noise, "exact depth, without the structured-light noise model");
  bool gpnet_ranges = false;
  render->add_flag("--gpnet-ranges", gpnet_ranges,
                   "tabletop: sample the camera from GP-net's ranges (d 0.4-1.1 m, phi 0-70 deg) "
                   "instead of --distance/--phi");
  std::string object_set, object_scaling = "none";
  render->add_option("--object-set", object_set,
                     "objects from this folder instead of the procedural set: mesh files, or one folder per "
                     "object (a mesh, or a URDF naming its collision and visual meshes, as pybullet's and YCB's)");
  render->add_option("--object-scaling", object_scaling, "with --object-set: none, gripper_fit or width_range")
      ->check(CLI::IsMember({"none", "gripper_fit", "width_range"}));
  CLI11_PARSE(app, argc, argv);

  try {
    std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ull);
    const auto camera = graspd::sim::thesis_camera();
    Eigen::Isometry3d T;
    graspd::sim::RayCastScene rc;
    std::string summary;
    const auto catalog = graspd::sim::load_object_set(object_set, graspd::sim::parse_object_scaling(object_scaling));
    graspd::sim::PlacementOptions placement;
    placement.catalog = catalog.get();
    if (scene == "tabletop") {
      const auto s = graspd::sim::make_tabletop_scene(objects, seed, placement);
      rc = s.ray_cast_scene();
      const double theta = std::uniform_real_distribution<double>(0, 2 * M_PI)(rng);  // thesis: uniform
      if (gpnet_ranges) {  // the ranges GP-net was trained on (thesis §4.3)
        distance = std::uniform_real_distribution<double>(0.4, 1.1)(rng);
        phi_deg = std::uniform_real_distribution<double>(0.0, 70.0)(rng);
      }
      T = graspd::sim::camera_on_sphere(s.workspace_centre, distance, phi_deg * M_PI / 180, theta);
      summary = "tabletop, " + std::to_string(s.objects.size()) + " objects:";
      for (const auto& o : s.objects) summary += " " + std::to_string(o.id) + "=" + o.shape;
    } else {
      const auto s = graspd::sim::make_domestic_scene(seed, placement);
      rc = s.ray_cast_scene();
      const size_t k = std::uniform_int_distribution<size_t>(0, s.furniture.supports.size() - 1)(rng);
      T = graspd::sim::robot_camera_pose(s.furniture, s.furniture.supports[k], rng);
      summary = "domestic " + s.furniture.kind + " with " + std::to_string(s.furniture.supports.size()) +
                " support surfaces, " + std::to_string(s.objects.size()) + " objects, camera on support " + std::to_string(k);
    }
    auto image = rc.render(camera, T);
    if (!no_noise) image.depth = graspd::sim::add_depth_noise(image.depth, camera.fx, {}, seed);
    std::filesystem::create_directories(out_dir);
    const graspd::formats::CameraInfo info = graspd::formats::camera_info(camera, T);
    if (!graspd::formats::write_depth_png(out_dir + "/depth.png", image.depth) ||
        !cv::imwrite(out_dir + "/mask.png", image.mask)) {
      throw std::runtime_error("cannot write into " + out_dir);
    }
    std::ofstream(out_dir + "/camera.json") << graspd::formats::camera_to_json(info).dump(2) << "\n";
    std::cout << "seed " << seed << ": " << summary << "\nwrote " << out_dir << "/depth.png, camera.json, mask.png\n";
  } catch (const std::exception& e) {
    std::cerr << "graspd-sim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
