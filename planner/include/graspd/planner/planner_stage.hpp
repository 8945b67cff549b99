#pragma once
/// @file
/// The planner stage of the one pipeline (DESIGN.md): a frame's candidates and its collision map
/// in, the ranked answer out, without DDS. graspd-planner and graspd-bench --in-process both call
/// it.

#include <map>
#include <vector>

#include "graspd/common/config.hpp"
#include "graspd/common/grasp.hpp"
#include "graspd/planner/grasp_checker.hpp"

namespace graspd::planner {

/// The answer to one frame.
struct Plan {
  /// As published: the collision-free grasps first, in the proposer's order (best first), then,
  /// with planner.publish_colliding, the colliding ones (flagged).
  std::vector<GraspProposal> grasps;
  size_t clear = 0;                    ///< the first `clear` grasps are collision-free
  std::map<GraspCheck, int> rejected;  ///< why the others were rejected
};

class PlannerStage {
 public:
  PlannerStage(const GripperConfig& gripper, const PlannerConfig& planner);

  /// Checks every candidate (base-frame poses set) against the map and ranks them.
  Plan plan(const octomap::OcTree& map, std::vector<GraspProposal> candidates) const;

 private:
  GraspChecker checker_;
  PlannerConfig config_;
};

}  // namespace graspd::planner
