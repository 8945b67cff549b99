#pragma once
/// @file
/// A grasp proposal in C++ terms (its wire conversions: graspd/common/grasp_wire.hpp).

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace graspd {

/// One parallel-jaw grasp in the GP-net representation (docs/architecture.md "Conventions"): TCP pose with
/// x = closing axis from the visible contact to the other, z = approach, y = z x x.
struct GraspProposal {
  Eigen::Isometry3d T_camera_grasp = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_base_grasp = Eigen::Isometry3d::Identity();
  Eigen::Vector3d contact_camera = Eigen::Vector3d::Zero();
  Eigen::Vector3d contact_base = Eigen::Vector3d::Zero();
  double width = 0;       ///< m between the contacts
  double confidence = 0;  ///< [0, 1]
  int u = 0, v = 0;       ///< pixel of the visible contact
  bool collision_free = false;

  /// Fills the base-frame fields from the camera-frame ones.
  void set_base_from_camera(const Eigen::Isometry3d& T_base_camera);
};

}  // namespace graspd
