#pragma once
/// @file
/// graspd's answer to a frame as a user reads it: the grasps, the stages' timings and, with the
/// arm, the arm's plans and how each grasp's orientation was chosen.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "graspd/common/grasp.hpp"

namespace graspd::formats {

/// A joint trajectory of an arm plan (trajectory_msgs/JointTrajectory's content).
struct TrajectoryInfo {
  struct Point {
    double time = 0;  ///< s from the trajectory's start
    std::vector<double> positions, velocities;
  };
  std::vector<std::string> joint_names;
  std::vector<Point> points;
};

/// The arm's motion for one grasp of a result (graspd/v1/arm_plans, planner.arm.enabled).
struct ArmPlanInfo {
  uint32_t grasp = 0;  ///< index into Result::grasps
  std::string status;  ///< "planned", "start_invalid", "out_of_reach", "no_ik", "grasp_collides",
                       ///< "approach_blocked", "lift_blocked", "no_path"
  std::string reason;  ///< why not, for a person
  double planning_ms = 0;
  TrajectoryInfo to_pregrasp, approach, lift;  ///< planned: the three parts, each from rest to rest
  bool reachable() const { return status == "planned"; }
};

struct ArmPlans {
  std::string robot;                     ///< the robot description planned for
  std::vector<std::string> joint_names;  ///< of the planning group
  std::vector<double> start;             ///< the posture planned from
  std::vector<ArmPlanInfo> plans;        ///< one per grasp planned
};

/// How graspd chose a grasp's orientation for the arm (planner.arm.enabled): the contacts are the
/// proposer's, the grasp's pose is turned `turn` rad about its closing axis from the proposer's,
/// and the arm takes it as it is or turned 180 deg about the approach (`flipped`, the same grasp for
/// a parallel jaw).
struct GraspChoice {
  uint32_t tried = 0;  ///< orientations the arm was planned for; 0: not planned
  double turn = 0;
  bool flipped = false;
};

/// The answer to one request.
struct Result {
  uint64_t request_id = 0;
  bool ok = false;
  /// "ok", "invalid_frame", "unavailable", "worker_failed", "timeout", "internal_error", "skipped"
  std::string status;
  std::string message;  ///< what went wrong (empty when ok)
  std::vector<GraspProposal> grasps;  ///< best first
  std::vector<std::pair<std::string, double>> timings_ms;
  /// With the service's arm planning on: the arm's plans for the best grasps.
  std::optional<ArmPlans> arm;
  /// With the arm: one per grasp, in the grasps' order.
  std::vector<GraspChoice> choices;
  /// What graspd noted about the frame beside its grasps (why it was not fused into its stream's
  /// map, ...).
  std::vector<std::string> notes;
};

/// The arm plan of grasp `grasp` of a result, or null (no arm planning, or that grasp not planned).
const ArmPlanInfo* arm_plan_of(const Result& result, uint32_t grasp);

}  // namespace graspd::formats
