#pragma once
/// @file
/// The arm's motion for one grasp: from the current joint state to the pre-grasp pose
/// through joint space (OMPL), then the approach and the lift as straight Cartesian lines of the
/// grasp frame through IK (graspd/common/gripper.hpp grasp_motion: the executed motion), every
/// motion checked against the ArmCollisionWorld, and each part timed within the joints' velocity
/// and acceleration limits. OMPL stays inside the implementation.

#include <memory>
#include <string>

#include <Eigen/Core>

#include "graspd/common/config.hpp"
#include "graspd/common/grasp.hpp"
#include "graspd/kinematics/robot.hpp"
#include "graspd/kinematics/trajectory.hpp"
#include "graspd/planner/arm_collision.hpp"

namespace graspd::planner {

struct ArmPlannerOptions {
  double time_budget_s = 0.5;      ///< for one grasp, IK and joint-space planning together
  double cartesian_step = 0.005;   ///< m between the IK waypoints of the approach and the lift
  /// rad (m) any joint may move between two waypoints of a Cartesian line: more is the arm
  /// flipping to another posture, not following the line.
  double max_joint_jump = 0.15;
  int grasp_ik_attempts = 6;       ///< IK solutions at the grasp tried before giving up
  double simplify_time_s = 0.02;   ///< of the budget, to shorten a planned path (a pass under way finishes)
  std::string planner = "RRTConnect";  ///< OMPL geometric planner: RRTConnect, RRT, BiTRRT, KPIECE1, LBKPIECE1, PRM
  double sample_period = 0.05;     ///< s between trajectory points at most
  uint64_t seed = 1;               ///< of the IK restarts
  double ik_time_budget_s = 0.005; ///< s for one IK solve at the grasp, restarts included
  int ik_max_attempts = 0;         ///< of one IK solve at the grasp at most, restarts included (0: the budget's)
};

enum class ArmPlanStatus {
  Planned,
  StartInvalid,     ///< the start posture leaves the joint limits or touches something
  OutOfReach,       ///< the grasp is farther from the arm's root than it can stretch
  NoIk,             ///< no joint positions put the gripper at the grasp pose
  GraspCollides,    ///< every posture at the grasp touches something
  ApproachBlocked,  ///< the straight approach from the pre-grasp pose is blocked or leaves the arm's reach
  LiftBlocked,      ///< the lift is
  NoPath,           ///< no collision-free path to the pre-grasp posture within the time budget
};
/// A readable name ("planned", "out of reach", ...).
const char* to_string(ArmPlanStatus status);

struct ArmPlan {
  ArmPlanStatus status = ArmPlanStatus::NoPath;
  std::string reason;  ///< for a person, when not planned
  /// Planned: from the start to the pre-grasp posture, from there to the grasp (the gripper then
  /// closes), and the lift; each timed from its own start, at rest at both ends.
  kinematics::JointTrajectory to_pregrasp, approach, lift;
  double planning_time_s = 0;
  /// Where the time went: IK at the grasp and the straight lines (every posture tried), the path to
  /// the pre-grasp posture (with OMPL when the straight motion was blocked) and its simplification.
  double lines_s = 0, transit_s = 0, simplify_s = 0;
  bool used_ompl = false;
  /// The joint-space query to the pre-grasp posture, once a posture at the grasp was found (planned
  /// or no path): the start and the pre-grasp posture.
  Eigen::VectorXd start, pregrasp;
  bool planned() const { return status == ArmPlanStatus::Planned; }
};

/// How the arm takes a grasp.
struct ArmTake {
  /// The gripper turned 180 deg about the approach: for a parallel jaw the same grasp (the fingers
  /// trade places), with the wrist half a turn from the grasp pose's. The trajectory then ends at
  /// the grasp pose turned so; the grasp itself, and the object's place between the fingers, stay.
  bool flipped = false;
  int ik_attempts = 0;  ///< IK solutions at the grasp tried; 0: ArmPlannerOptions::grasp_ik_attempts
};

/// How the orientation of one grasp was chosen for the arm (PlannerStage): the contacts stay, the
/// gripper is turned about the closing axis (x) by `turn` from the proposer's orientation, and
/// the arm takes it flipped or not (ArmTake).
struct GraspChoice {
  int tried = 0;        ///< orientations the arm was planned for (0: not planned)
  double turn = 0;      ///< rad about the closing axis from the proposer's orientation
  bool flipped = false;
};

/// The grasp pose as the arm takes it (flipped: turned 180 deg about its approach, z).
Eigen::Isometry3d arm_pose(const Eigen::Isometry3d& T_base_grasp, bool flipped);

/// Plans grasps for one robot; not thread-safe (its IK restarts and OMPL draw random numbers): one
/// planner per thread, the world shared.
class ArmPlanner {
 public:
  ArmPlanner(const kinematics::RobotDescription& robot, const GripperConfig& gripper, ArmPlannerOptions options = {});
  ~ArmPlanner();
  ArmPlanner(ArmPlanner&&) noexcept;
  ArmPlanner& operator=(ArmPlanner&&) noexcept;

  /// The plan of a base-frame grasp from `start` (the planning group's joints) in `world`, whose
  /// robot must be this planner's, and which has passed the gripper check (GraspChecker): on the
  /// approach and the lift the gripper's own links are not checked against the map again. What lies
  /// between the open fingers at the grasp is the object: an obstacle on the way to the pre-grasp
  /// pose, not on the approach and the lift. time_budget_s
  /// > 0 replaces the options' budget for this grasp.
  ArmPlan plan(const ArmCollisionWorld& world, const Eigen::VectorXd& start, const GraspProposal& grasp,
               double time_budget_s = 0, ArmTake take = {});

  /// The region the object occupies at a grasp (the gripper's `held` region, grown by half a
  /// voxel's diagonal as the gripper check grows it): not an obstacle for the approach and the lift.
  ArmCollisionWorld::Box object_region(const GraspProposal& grasp, double voxel_size) const;

  const ArmPlannerOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::planner
