#pragma once
/// @file
/// Collision checks of the gripper model against the OctoMap of what the camera saw: at the grasp,
/// along the approach from the pre-grasp pose, and along the lift (DESIGN.md execution).
///
/// The model is three boxes in the grasp frame (palm, and two fingers opened to the grasp width
/// plus planner.collision_margin). An occupied voxel collides when its centre lies in a box
/// dilated by half the voxel size. Voxels in the space between the fingers are ignored: that is
/// the object. Because a voxel holding the object's surface can have its centre up to half a
/// voxel diagonal outside that surface, the ignored region reaches that far too: obstacles closer
/// than about one voxel to the contact surfaces cannot be told apart from the object. On the lift,
/// what was between the fingers at the grasp rises with them and is no obstacle either.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspd/common/config.hpp"
#include "graspd/common/grasp.hpp"

namespace octomap {
class OcTree;
}

namespace graspd::planner {

/// Why a grasp was rejected, or that it is clear.
enum class GraspCheck {
  Clear,
  FromBelow,          ///< approach points upward more than planner.max_upward_approach_deg
  GraspCollides,      ///< palm or a finger overlaps occupied space at the grasp pose
  ApproachCollides,   ///< ... on the way from the pre-grasp pose
  LiftCollides,       ///< ... while lifting
};

/// A readable name for a check outcome ("clear", "approach collides", ...).
const char* to_string(GraspCheck check);

/// An axis-aligned box in the grasp frame.
struct Box {
  Eigen::Vector3d min, max;
  bool contains(const Eigen::Vector3d& p, double dilation) const {
    return (p.array() >= min.array() - dilation).all() && (p.array() <= max.array() + dilation).all();
  }
};

/// The gripper in its grasp frame for an opening width (origin at the TCP, x closing, z approach).
struct GripperModel {
  Box palm, near_finger, far_finger;
  Box between;  ///< the space between the fingers (the object)

  static GripperModel at_width(const GripperConfig& gripper, double width, double margin);
};

class GraspChecker {
 public:
  GraspChecker(const GripperConfig& gripper, const PlannerConfig& planner);

  /// Checks one base-frame grasp against the map.
  GraspCheck check(const octomap::OcTree& map, const GraspProposal& grasp) const;

 private:
  GripperConfig gripper_;
  PlannerConfig planner_;
};

/// Reads a map written with octomap::OcTree::writeBinaryData at `resolution`; null when the bytes
/// are not one.
std::unique_ptr<octomap::OcTree> read_collision_map(const uint8_t* data, size_t size, double resolution);

}  // namespace graspd::planner
