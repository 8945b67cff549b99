#pragma once
/// @file
/// The planner stage of the one pipeline: a frame's candidates and its collision map
/// in, the ranked answer out, without DDS. graspd-planner and graspd-bench --in-process both call
/// it.

#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "graspd/common/config.hpp"
#include "graspd/common/grasp.hpp"
#include "graspd/planner/arm_planner.hpp"
#include "graspd/planner/arm_robot.hpp"
#include "graspd/planner/config.hpp"
#include "graspd/planner/grasp_checker.hpp"

namespace graspd::planner {

/// The proposer's grasp turned by `angle` (rad) about its closing axis: both contacts stay where
/// they are.
GraspProposal turned(const GraspProposal& grasp, double angle);

/// The proposer's grasp moved `distance` (m) back along its approach (-z of the grasp frame):
/// the contact stays where it is, the fingers close on it nearer their tips.
GraspProposal backed_off(const GraspProposal& grasp, double distance);

/// The turns (rad) of a contact's orientations, nearest first: 0, then +-step_deg, +-2 step_deg,
/// ... up to max_deg (180 once); step_deg 0: 0 only.
std::vector<double> turn_angles(double step_deg, double max_deg);

/// The answer to one frame.
struct Plan {
  /// As published: the collision-free grasps first, in the proposer's order (best first), then,
  /// with planner.publish_colliding, the colliding ones (flagged).
  std::vector<GraspProposal> grasps;
  size_t clear = 0;                    ///< the first `clear` grasps are collision-free
  std::map<GraspCheck, int> rejected;  ///< why the others were rejected
  size_t backed_off = 0;  ///< candidates taken planner.back_off back because they collided where proposed
  size_t turned = 0;      ///< candidates taken turned (planner.turn_step_deg) because they failed the check where proposed
  /// With planner.unseen_space "prefer": the clear grasps that approach through unseen space
  /// (ranked after the others).
  size_t through_unseen = 0;
  /// With planner.arm.enabled, one per grasp: its arm motion, or nullopt where it was not planned
  /// (below the top planner.arm.top_k, past the frame's budget, or colliding). The collision-free
  /// grasps are ranked reachable first, then those not planned, then those the arm cannot reach.
  std::vector<std::optional<ArmPlan>> arm;
  /// With planner.arm.enabled, one per grasp: the orientation the arm was planned for.
  std::vector<GraspChoice> choices;
  size_t reachable = 0;  ///< the first `reachable` grasps have a planned arm motion
  double arm_world_ms = 0;  ///< building the arm's collision world for the frame
  double arm_ms = 0;        ///< the arm's planning for the frame, its world included
  Eigen::VectorXd arm_start;  ///< the posture the arm was planned from
};

class PlannerStage {
 public:
  /// @throws ConfigError when planner.arm is on and its robot description, URDF or allowed-collision
  /// cache cannot be read
  PlannerStage(const GripperConfig& gripper, const PlannerConfig& planner);
  ~PlannerStage();

  /// Checks every candidate (base-frame poses set) against the map and ranks them; with arm
  /// planning, plans the best from `start` (the planning group's joints; null: the home posture).
  /// A candidate that collides is checked again planner.back_off back along its approach and,
  /// where that is clear, taken there. Without the arm, one that is still not clear (or points
  /// upward, or approaches through unseen space) is checked turned about its closing axis
  /// (turn_angles of planner.turn_step_deg and max_turn_deg, nearest first; unseen space as
  /// planner.turn_unseen_space says) and taken at the first clear turn.
  ///
  /// With the arm, the best planner.arm.top_k candidates that have a collision-free orientation
  /// are planned: for each, its orientations (the proposer's, then turned about the closing axis,
  /// nearest first; each right after it flipped, the same grasp for a parallel jaw) that pass the
  /// gripper check are planned in turn until the arm reaches one, within the grasp's budget. A
  /// candidate whose own orientation collides can so be taken turned. The grasp published is the
  /// orientation the arm reaches, or, where it reaches none, the nearest clear one.
  ///
  /// `seen`: where the frame (and with a kept map its stream) saw; the gripper check respects it as
  /// planner.unseen_space says (GraspChecker). Null: unseen counts as free.
  Plan plan(const octomap::OcTree& map, std::vector<GraspProposal> candidates, const Eigen::VectorXd* start = nullptr,
            const SeenSpace* seen = nullptr) const;

  /// The robot the arm is planned for; null when planner.arm is off.
  const kinematics::RobotDescription* robot() const;
  /// The same with its links' geometry (for the scene's self filter); null when planner.arm is off.
  const ArmRobot* arm() const { return arm_.get(); }

 private:
  /// One candidate's orientations, nearest the proposer's first: (turn, flipped).
  std::vector<std::pair<double, bool>> orientations() const;
  GraspChecker checker_;
  GripperConfig gripper_;
  PlannerConfig config_;
  std::unique_ptr<ArmRobot> arm_;  ///< planner.arm.enabled
};

}  // namespace graspd::planner
