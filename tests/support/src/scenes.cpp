#include "graspd/testing/scenes.hpp"

#include "graspd/formats/files.hpp"

#include <cmath>
#include <stdexcept>

namespace graspd::testing {
namespace {
Eigen::Isometry3d standing(double height, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0, 0, 0.5 * height);
  return T;
}
}  // namespace

Scene named_scene(const std::string& name, double yaw) {
  if (name == "box") return Scene::table_with({Shape::box({0.05, 0.07, 0.10}, standing(0.10, yaw), 2)});
  if (name == "cylinder") return Scene::table_with({Shape::cylinder(0.03, 0.12, standing(0.12, yaw), 2)});
  if (name == "wide-box") return Scene::table_with({Shape::box({0.20, 0.20, 0.15}, standing(0.15, yaw), 2)});
  if (name == "empty") return Scene::table_with({});
  throw std::invalid_argument("unknown scene '" + name + "' (box, cylinder, wide-box, empty)");
}

formats::DepthRequest make_request(const Scene& scene, const View& view, Rendering* rendering) {
  const PinholeCamera cam = thesis_camera();
  const Eigen::Isometry3d T = look_at_sphere({0, 0, 0.05}, view.distance, view.phi, view.theta);
  Rendering r = render(scene, cam, T);
  formats::DepthRequest req;
  req.depth = formats::depth_to_millimetres(r.depth);
  req.camera = formats::camera_info(cam, T);  // depth_unit 0.001: millimetres
  if (rendering) *rendering = std::move(r);
  return req;
}

}  // namespace graspd::testing
