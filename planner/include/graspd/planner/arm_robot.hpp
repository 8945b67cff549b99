#pragma once
/// @file
/// The robot the arm is planned for, loaded once: its description, its links' collision geometry
/// and its allowed-collision matrix (cached beside the description).

#include <string>

#include "graspd/kinematics/robot.hpp"
#include "graspd/kinematics/robot_geometry.hpp"

namespace graspd::planner {

struct ArmRobot {
  kinematics::RobotDescription robot;
  kinematics::RobotGeometry geometry;
  kinematics::AllowedCollisions allowed;
};

/// The description at `path` (planner.arm.robot; empty: the shipped models/robots/tiago_like.yaml).
/// @throws ConfigError naming planner.arm.robot when the description, its URDF or its
///         allowed-collision cache cannot be read
ArmRobot load_arm_robot(const std::string& path);

}  // namespace graspd::planner
