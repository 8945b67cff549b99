#pragma once
/// @file
/// Camera model and rigid-transform helpers shared by every component.
/// Camera frame: OpenCV/ROS optical (x right, y down, z forward). Base frame: z up.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace graspd {

/// An ideal pinhole camera (distortion is removed by perception before anyone deprojects).
struct PinholeCamera {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;

  /// Builds the camera from a row-major 3x3 K.
  static PinholeCamera from_k(int width, int height, const double* k);
  /// Row-major 3x3 K.
  std::array<double, 9> k() const;

  /// The camera-frame point at pixel (u, v) with depth z (metres along the optical axis).
  Eigen::Vector3d deproject(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
  /// The pixel (u, v) a camera-frame point projects to (z must be > 0).
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }
  bool contains(double u, double v) const { return u >= 0 && v >= 0 && u < width && v < height; }
};

/// A 4x4 row-major array as a rigid transform (no checks: see rigid_transform_error()).
Eigen::Isometry3d isometry_from_row_major(const double* m16);
/// Writes a transform as a 4x4 row-major array.
void isometry_to_row_major(const Eigen::Isometry3d& T, double* m16);
/// Why a 4x4 matrix is not a rigid transform (finite, orthonormal rotation with det +1, last row
/// 0 0 0 1, within tol), or nothing when it is one.
std::optional<std::string> rigid_transform_error(const Eigen::Matrix4d& m, double tol = 1e-3);

/// A rotation whose columns are the given x and z axes (y = z x x); x, z orthonormal.
Eigen::Matrix3d rotation_from_xz(const Eigen::Vector3d& x, const Eigen::Vector3d& z);

/// The convex hull of 2-D points, counter-clockwise, without collinear points (Andrew's monotone
/// chain); fewer than three points come back as they are, sorted.
std::vector<Eigen::Vector2d> convex_hull_2d(std::vector<Eigen::Vector2d> points);

/// Whether p lies inside a counter-clockwise convex polygon of three corners or more, or on its edge.
bool inside_outline(const std::vector<Eigen::Vector2d>& outline, const Eigen::Vector2d& p);

/// Distance from p to a counter-clockwise convex polygon, 0 inside.
double distance_to_outline(const std::vector<Eigen::Vector2d>& outline, const Eigen::Vector2d& p);

}  // namespace graspd
