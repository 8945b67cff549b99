#pragma once
/// @file
/// Collision checks of the gripper against the OctoMap of what the camera saw, along the motion
/// that is executed (the model is graspd/common/gripper.hpp, the same the
/// proposer and the grasp trial use): the open gripper (approach_opening) at the pre-grasp pose,
/// along the approach and at the grasp; the closing sweep; the lift with what it holds.
///
/// The solid parts (palm, two fingers) are grown by planner.collision_margin. An occupied voxel
/// collides when its centre lies in a part dilated by half the voxel size. The object is what lies
/// between the open fingers from the visible contact (x = -width / 2) to the far pad
/// (GripperGeometry::held: the unseen far side may be wider than proposed). Because a voxel
/// holding the object's surface can have its centre up to half a voxel diagonal outside that
/// surface, and the depth's noise moves the surface too, the object's region reaches that far, and
/// at least planner.object_tolerance: obstacles closer than that to it cannot be told apart from
/// the object. Beyond the far pad it reaches half a voxel diagonal only: what is farther is in the
/// far finger's way (an object wider than the open gripper jams it). A support's unseen body (SeenSpace::supports) is solid to the palm and both fingers
/// at the grasp and along the approach, the object's region or not: it is what the object stands
/// on or a board above it, never the object. The closing sweep: the near finger closes from its open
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
#include "graspd/planner/config.hpp"

namespace octomap {
class OcTree;
}

namespace graspd {
class SightLines;
}

namespace graspd::planner {

class SceneMap;
class Supports;

/// Where space was seen free for a frame: along its own sight lines, and with a map kept over
/// frames wherever one of them saw (free or occupied: an occupied voxel is the collision checks').
/// With `supports`, the unseen body of the surfaces the frame saw from above is solid to the
/// gripper (PlannerStage::plan finds them).
struct SeenSpace {
  const SightLines* frame = nullptr;
  const SceneMap* kept = nullptr;
  const Supports* supports = nullptr;
  bool seen(const Eigen::Vector3d& p_base) const;
};

/// Why a grasp was rejected, or that it is clear.
enum class GraspCheck {
  Clear,
  FromBelow,          ///< approach points upward more than planner.max_upward_approach_deg
  GraspCollides,      ///< the open gripper overlaps occupied space at the grasp pose
  ApproachCollides,   ///< ... at the pre-grasp pose or on the way from it
  CloseCollides,      ///< the near finger would touch something before the visible contact
  LiftCollides,       ///< ... while lifting
  ApproachUnseen,     ///< the gripper would be in space no frame saw (planner.unseen_space)
  SupportCollides,    ///< at the grasp or on the approach, in a support's unseen body (planner.support)
};

/// A readable name for a check outcome ("clear", "approach collides", ...).
const char* to_string(GraspCheck check);

class GraspChecker {
 public:
  GraspChecker(const GripperConfig& gripper, const PlannerConfig& planner);

  /// Checks one base-frame grasp against the map. With `seen`, unseen space is respected as
  /// planner.unseen_space says (docs/service.md "Unseen space"): "contact", the near finger at the
  /// grasp must be in seen space but within half a voxel in front of the visible contact (the
  /// contact was really seen); "avoid", the palm too, and both at every pose of the approach. The
  /// far finger, on the object's unseen side, may always be in unseen space. "free": not checked.
  GraspCheck check(const octomap::OcTree& map, const GraspProposal& grasp, const SeenSpace* seen = nullptr) const;
  /// The same with unseen space respected as `unseen_space` says ("free", "contact", "avoid", or
  /// "prefer", which is checked as "avoid").
  GraspCheck check(const octomap::OcTree& map, const GraspProposal& grasp, const SeenSpace* seen,
                   const std::string& unseen_space) const;

 private:
  GripperConfig gripper_;
  PlannerConfig planner_;
};

/// Reads a map written with octomap::OcTree::writeBinaryData at `resolution`; null when the bytes
/// are not one.
std::unique_ptr<octomap::OcTree> read_collision_map(const uint8_t* data, size_t size, double resolution);

}  // namespace graspd::planner
