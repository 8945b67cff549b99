#pragma once
/// @file
/// An antipodal grasp fixes the contacts, not the approach: the gripper can come from any
/// direction about the closing axis. The data generator tries n rotations (thesis alg. 5.2: 12,
/// every 30 deg) against the scene and labels the grasp with the middle of the widest run of clear
/// ones, as GP-net+'s generator does.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspd/datagen/antipodal.hpp"
#include "graspd/sim/clearance.hpp"

namespace graspd::datagen {

/// The grasp frame of `g` (mesh frame) on the object at T_world_object, turned about the closing
/// axis by k / n of a turn: origin between the contacts (the TCP), x the closing axis, z the
/// approach. Rotation 0 approaches most nearly straight down (world -z); where the closing axis is
/// vertical, along world +x.
Eigen::Isometry3d hinge_pose(const AntipodalGrasp& g, const Eigen::Isometry3d& T_world_object, int k, int n = 12);

struct HingeLabel {
  std::vector<bool> clear;           ///< per rotation k
  std::vector<std::string> blocker;  ///< per rotation, why it is not clear ("" when it is)
  /// The middle rotation of each run of clear ones (lower middle of an even run), the widest run
  /// first, ties to the one nearer rotation 0; empty when no rotation is clear.
  std::vector<int> orientations;

  bool any() const { return !orientations.empty(); }
};

/// Checks the n rotations of grasp `g` on object `target` of the scene behind `clearance`.
HingeLabel label_hinges(const sim::GraspClearance& clearance, std::size_t target, const AntipodalGrasp& g,
                        const Eigen::Isometry3d& T_world_object, int n = 12);

}  // namespace graspd::datagen
