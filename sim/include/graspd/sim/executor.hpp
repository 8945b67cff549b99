#pragma once
/// @file
/// What executes a grasp in a simulated scene. Today that is the thesis's free-flying parallel-jaw
/// gripper (DESIGN.md "Execution": pre-grasp, linear approach, close with a force limit, lift);
/// an arm (inverse kinematics, a planned trajectory to the pre-grasp pose, reachability) takes its
/// place behind this interface later, so scenes, the mock robot and the benchmark never change.

#include <Eigen/Geometry>

#include "graspd/common/config.hpp"
#include "graspd/sim/grasp_trial.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::sim {

class GraspExecutor {
 public:
  virtual ~GraspExecutor() = default;
  /// Executes a grasp (TCP pose in the world frame, proposed width) on the scene as it stands;
  /// the scene itself is not changed (the caller removes a lifted object).
  virtual TrialResult execute(const TabletopScene& scene, const Eigen::Isometry3d& T_world_grasp, double width) const = 0;
  virtual TrialResult execute(const DomesticScene& scene, const Eigen::Isometry3d& T_world_grasp, double width) const = 0;
};

/// The gripper alone, moved by the world (no arm, nothing out of reach): run_grasp_trial.
class FreeFlyingGripper final : public GraspExecutor {
 public:
  explicit FreeFlyingGripper(const GripperConfig& gripper, const TrialConfig& trial = {})
      : gripper_(gripper), trial_(trial) {}
  TrialResult execute(const TabletopScene& scene, const Eigen::Isometry3d& T_world_grasp, double width) const override {
    return run_grasp_trial(scene, T_world_grasp, width, gripper_, trial_);
  }
  TrialResult execute(const DomesticScene& scene, const Eigen::Isometry3d& T_world_grasp, double width) const override {
    return run_grasp_trial(scene, T_world_grasp, width, gripper_, trial_);
  }

 private:
  GripperConfig gripper_;
  TrialConfig trial_;
};

}  // namespace graspd::sim
