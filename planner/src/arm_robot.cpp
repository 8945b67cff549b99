#include "graspd/planner/arm_robot.hpp"

#include "graspd/common/config.hpp"

namespace graspd::planner {

ArmRobot load_arm_robot(const std::string& path) {
  auto robot = kinematics::load_robot(path.empty() ? kinematics::default_robot_path() : path);
  if (!robot) throw ConfigError("planner.arm.robot: " + robot.error());
  auto geometry = kinematics::RobotGeometry::load(*robot);
  if (!geometry) throw ConfigError("planner.arm.robot: " + geometry.error());
  auto allowed = kinematics::cached_allowed_collisions(*geometry, *robot, robot->allowed_collisions_path);
  if (!allowed) throw ConfigError("planner.arm.robot: " + allowed.error());
  return {std::move(*robot), std::move(*geometry), std::move(*allowed)};
}

}  // namespace graspd::planner
