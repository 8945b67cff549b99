#pragma once
/// @file
/// A small exact ray caster for test frames: boxes and capped cylinders (a table is a box) with
/// known poses, seen by a pinhole camera. The full renderer of sim/ replaces it for scenes.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "graspd/common/geometry.hpp"

namespace graspd::testing {

struct Shape {
  enum class Kind { Box, Cylinder } kind = Kind::Box;
  Eigen::Isometry3d T_world_shape = Eigen::Isometry3d::Identity();  ///< centre; cylinder axis = local z
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< box: half sizes; cylinder: (r, r, half height)
  int id = 0;                                                ///< instance id written to the mask (> 0)

  static Shape box(const Eigen::Vector3d& size, const Eigen::Isometry3d& pose, int id);
  static Shape cylinder(double radius, double height, const Eigen::Isometry3d& pose, int id);
  /// Ray parameter of the first hit (t > 0) along origin + t * dir, or a negative value.
  double intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;
};

struct Scene {
  std::vector<Shape> shapes;
  /// A 1.2 x 1.2 m table, top surface at z = 0, and an object standing on it.
  static Scene table_with(const std::vector<Shape>& objects);
};

/// The thesis's simulated camera (its public code's): 640x480, fx 620.3, fy 620.7, cx 331.3, cy 235.2.
PinholeCamera thesis_camera();

/// A camera on a sphere around `target`: distance d, polar angle phi from the vertical, azimuth
/// theta (radians), looking at the target, image x pointing right (optical frame in world).
Eigen::Isometry3d look_at_sphere(const Eigen::Vector3d& target, double d, double phi, double theta);

struct Rendering {
  cv::Mat1f depth;  ///< metres along the optical axis, NaN = nothing hit
  cv::Mat1w mask;   ///< instance id, 0 = nothing
};

/// Renders depth and instance mask; readings beyond max_range are dropped.
Rendering render(const Scene& scene, const PinholeCamera& camera, const Eigen::Isometry3d& T_world_camera,
                 double max_range = 3.0);

}  // namespace graspd::testing
