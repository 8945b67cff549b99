#pragma once
/// @file
/// The simulated depth camera: exact ray casting of triangle meshes with Embree (one ray per
/// pixel, through the pixel's centre), depth along the optical axis and an instance mask.
/// Embree stays inside the implementation.

#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "graspd/common/geometry.hpp"
#include "graspd/sim/mesh.hpp"

namespace graspd::sim {

/// A rendered frame.
struct DepthImage {
  cv::Mat1f depth;  ///< metres along the optical axis, NaN = no return
  cv::Mat1w mask;   ///< instance id of the surface hit, 0 = nothing
};

/// A static scene of meshes in the world frame, ready to be rendered from any camera pose.
class RayCastScene {
 public:
  RayCastScene();
  ~RayCastScene();
  RayCastScene(RayCastScene&&) noexcept;
  RayCastScene& operator=(RayCastScene&&) noexcept;

  /// Adds a mesh placed at T_world_mesh with an instance id (> 0) for the mask.
  void add(const TriangleMesh& mesh, const Eigen::Isometry3f& T_world_mesh, uint16_t id);
  /// Builds the acceleration structure (call after the last add, before rendering).
  void commit();
  /// Renders from a camera (optical frame in world); returns beyond max_range become no return.
  DepthImage render(const PinholeCamera& camera, const Eigen::Isometry3d& T_world_camera, double max_range = 4.0) const;
  /// The first hit along a world ray (distance), or a negative value; for visibility tests.
  /// `normal`, when given, gets the hit triangle's unit normal in the world frame, oriented as its
  /// vertices wind (outward for a closed, outward-wound mesh).
  double cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, uint16_t* id = nullptr,
              Eigen::Vector3d* normal = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::sim
