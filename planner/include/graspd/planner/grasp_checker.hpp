#pragma once
/// @file
/// Collision checks of the gripper against the OctoMap of what the camera saw, along the motion
/// that is executed (DESIGN.md execution; the model is graspd/common/gripper.hpp, the same the
/// proposer and the grasp trial use): the open gripper (approach_opening) at the pre-grasp pose,
/// along the approach and at the grasp; the closing sweep; the lift with what it holds.
///
/// The solid parts (palm, two fingers) are grown by planner.collision_margin. An occupied voxel
/// collides when its centre lies in a part dilated by half the voxel size. The object is what lies
/// between the open fingers from the visible contact (x = -width / 2) to the far pad
/// (GripperGeometry::held: the unseen far side may be wider than proposed). Because a voxel
/// holding the object's surface can have its centre up to half a voxel diagonal outside that
/// surface, the object's region reaches that far too: obstacles closer than about one voxel to it
/// cannot be told apart from the object. The closing sweep: the near finger closes from its open
/// position onto the visible contact, so the space it sweeps must be free. On the lift, what was
/// the object at the grasp rises with the gripper and is no obstacle.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspd/common/config.hpp"
#include "graspd/common/grasp.hpp"
#include "graspd/common/gripper.hpp"

namespace octomap {
class OcTree;
}

namespace graspd::planner {

class SceneMap;

/// Why a grasp was rejected, or that it is clear.
enum class GraspCheck {
  Clear,
  FromBelow,          ///< approach points upward more than planner.max_upward_approach_deg
  GraspCollides,      ///< the open gripper overlaps occupied space at the grasp pose
  ApproachCollides,   ///< ... at the pre-grasp pose or on the way from it
  CloseCollides,      ///< the near finger would touch something before the visible contact
  LiftCollides,       ///< ... while lifting
  ApproachUnseen,     ///< the gripper would pass through space no frame of the kept map saw
};

/// A readable name for a check outcome ("clear", "approach collides", ...).
const char* to_string(GraspCheck check);

class GraspChecker {
 public:
  GraspChecker(const GripperConfig& gripper, const PlannerConfig& planner);

  /// Checks one base-frame grasp against the map. With `known` (a map kept over frames, which
  /// knows free from unseen space), the open gripper must also approach and reach the grasp
  /// through space a frame saw free: only the fingers may pass through unseen space, and only in
  /// the slab behind the visible contact as deep as the gripper opens (the object's unseen side).
  GraspCheck check(const octomap::OcTree& map, const GraspProposal& grasp, const SceneMap* known = nullptr) const;

 private:
  GripperConfig gripper_;
  PlannerConfig planner_;
};

/// Reads a map written with octomap::OcTree::writeBinaryData at `resolution`; null when the bytes
/// are not one.
std::unique_ptr<octomap::OcTree> read_collision_map(const uint8_t* data, size_t size, double resolution);

}  // namespace graspd::planner
