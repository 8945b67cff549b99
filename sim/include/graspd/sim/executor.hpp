#pragma once
/// @file
/// What executes a grasp in a simulated scene: the thesis's free-flying parallel-jaw gripper
/// (docs/architecture.md "Conventions": pre-grasp, linear approach, close with a force limit, lift), or the
/// robot's arm following its planned trajectories (arm_executor.hpp). Scenes, the mock robot and
/// the benchmark only see this interface.

#include <Eigen/Geometry>

#include "graspd/common/config.hpp"
#include "graspd/kinematics/trajectory.hpp"
#include "graspd/sim/grasp_trial.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::sim {

/// The arm's planned motion to a grasp (the planner's ArmPlan): the planning group's joints, each
/// trajectory timed from its own start.
struct ArmMotion {
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();  ///< where the robot stands
  kinematics::JointTrajectory to_pregrasp;  ///< from the start posture to the pre-grasp posture
  kinematics::JointTrajectory approach;     ///< to the grasp; the gripper closes at its end
  kinematics::JointTrajectory lift;         ///< up from the grasp
};

/// What the robot is told to do.
struct GraspCommand {
  Eigen::Isometry3d T_world_grasp = Eigen::Isometry3d::Identity();  ///< TCP pose of the grasp
  double width = 0;                                                  ///< m, the proposed opening
  /// The arm's motion to the grasp; null when none was planned. The free gripper ignores it.
  const ArmMotion* arm = nullptr;
};

class GraspExecutor {
 public:
  virtual ~GraspExecutor() = default;
  /// Executes a grasp on the scene as it stands; the scene itself is not changed (the caller
  /// removes a lifted object).
  virtual TrialResult execute(const TabletopScene& scene, const GraspCommand& command) const = 0;
  virtual TrialResult execute(const DomesticScene& scene, const GraspCommand& command) const = 0;
};

/// The gripper alone, moved by the world (no arm, nothing out of reach): run_grasp_trial.
class FreeFlyingGripper final : public GraspExecutor {
 public:
  explicit FreeFlyingGripper(const GripperConfig& gripper, const TrialConfig& trial = {})
      : gripper_(gripper), trial_(trial) {}
  TrialResult execute(const TabletopScene& scene, const GraspCommand& command) const override {
    return run_grasp_trial(scene, command.T_world_grasp, command.width, gripper_, trial_);
  }
  TrialResult execute(const DomesticScene& scene, const GraspCommand& command) const override {
    return run_grasp_trial(scene, command.T_world_grasp, command.width, gripper_, trial_);
  }

 private:
  GripperConfig gripper_;
  TrialConfig trial_;
};

}  // namespace graspd::sim
