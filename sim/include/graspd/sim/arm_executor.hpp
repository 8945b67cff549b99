#pragma once
/// @file
/// The robot's arm executing a grasp in a simulated scene. It follows the planner's
/// trajectories (ArmMotion): first every link of the robot, the URDF's collision shapes, is
/// checked against the scene's true geometry (furniture, table, objects) along the whole motion,
/// no link moving more than 5 mm between two checks; then the trial of grasp_trial.hpp runs with
/// the palm welded to the wrist of a Simbody multibody built from the same URDF (pin and slider
/// mobilizers, the links' masses and inertias) whose joints are position-controlled along the
/// approach, held while the gripper closes with the configured force, and moved along the lift.
/// The arm gives up (approach collides) when it has to push the gripper harder than
/// TrialConfig::approach_force_limit, as the free gripper does. Simbody, FCL and urdfdom stay
/// inside arm_executor.cpp.

#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <tl/expected.hpp>

#include "graspd/config/config.hpp"
#include "graspd/kinematics/robot.hpp"
#include "graspd/sim/episode.hpp"
#include "graspd/sim/executor.hpp"

namespace graspd::sim {

class ArmExecutor final : public GraspExecutor {
 public:
  /// The executor of `robot` with the gripper of the one model (GripperConfig). Fails with the
  /// reason when the robot's URDF has no usable geometry.
  static tl::expected<ArmExecutor, std::string> create(const kinematics::RobotDescription& robot,
                                                        const GripperConfig& gripper, const TrialConfig& trial = {});
  ~ArmExecutor() override;
  ArmExecutor(ArmExecutor&&) noexcept;
  ArmExecutor& operator=(ArmExecutor&&) noexcept;

  /// Unreachable without an arm motion, or when the motion is not the planning group's, its parts
  /// do not join, or it does not lead the TCP to the grasp; ArmCollides when a link hits the scene
  /// on the way (the gripper's own links on the approach and the lift are the trial's to check);
  /// otherwise the trial's outcome.
  TrialResult execute(const TabletopScene& scene, const GraspCommand& command) const override;
  TrialResult execute(const DomesticScene& scene, const GraspCommand& command) const override;

  /// The camera's pose in the world (RobotDescription::camera_frame) with the base at
  /// T_world_base, the planning group at its home posture and the other joints on the way to the
  /// camera (the head's) turned so that it looks at `target`, as far as their limits allow.
  /// Throws std::logic_error when the robot names no camera.
  Eigen::Isometry3d camera_pose(const Eigen::Isometry3d& T_world_base, const Eigen::Vector3d& target) const;

  const kinematics::RobotDescription& robot() const;

 private:
  struct Impl;
  explicit ArmExecutor(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The executor of the robot graspd plans for (`config.planner.arm.robot`; the shipped robot when
/// empty) with the configured gripper. Throws ConfigError with the reason when the description
/// cannot be loaded or names no camera_frame.
ArmExecutor arm_executor(const Config& config);

/// Where a mobile robot stands to look at an episode's view, and where its camera then is.
struct RobotStance {
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();    ///< its base frame (graspd's)
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();  ///< its head camera
};

/// At the table or in front of the furniture, on the side the protocol's camera looked from and
/// facing the way it looked (robot_base_pose), the head turned to the view's target: every attempt
/// sees the scene from a new place, as the thesis's protocols do. The base (`base_radius`, m) keeps
/// `clearance` (m) from the table or the furniture and its walls.
RobotStance robot_stance(const ArmExecutor& arm, const Episode& episode, const Episode::View& view,
                         double base_radius = 0.27, double clearance = 0.05);

}  // namespace graspd::sim
