#pragma once
/// @file
/// Joint trajectories and their timing: a path of joint-space waypoints (straight lines between
/// them) timed within each joint's velocity limit (the URDF's) and acceleration limit (the robot
/// description's), as trajectory_msgs/JointTrajectory carries it. The planner writes them and the
/// simulated arm follows them.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspd/kinematics/chain.hpp"

namespace graspd::kinematics {

struct TrajectoryPoint {
  double time = 0;            ///< s from the trajectory's start
  Eigen::VectorXd position;   ///< rad or m, in joint_names' order
  Eigen::VectorXd velocity;   ///< rad/s or m/s
};

struct JointTrajectory {
  std::vector<std::string> joint_names;
  std::vector<TrajectoryPoint> points;
  double duration() const { return points.empty() ? 0 : points.back().time; }
  /// The position at time t (clamped into the trajectory), linear between the points.
  Eigen::VectorXd position_at(double t) const;
};

/// How a path is timed.
enum class Timing {
  /// Every segment its own trapezoidal velocity profile, at rest at each waypoint: the path is
  /// followed exactly, every joint within its velocity and acceleration limits (a planned path of
  /// a few waypoints).
  StopAtWaypoints,
  /// One trapezoidal profile along the whole path, its speed the slowest any segment allows: no
  /// stops between closely spaced waypoints (the Cartesian lines of the approach and the lift). The
  /// velocities stay within the limits; where the path turns at a waypoint the joints' velocities
  /// change direction at once, by as much as the path turns there.
  Continuous,
};

/// Times waypoints (at least one; consecutive duplicates are dropped) of chain's joints:
/// positions and velocities at every waypoint and at least every `sample_period` s between them.
JointTrajectory time_parameterise(const KinematicChain& chain, const Eigen::VectorXd& max_acceleration,
                                  const std::vector<Eigen::VectorXd>& waypoints, Timing timing,
                                  double sample_period = 0.05);

}  // namespace graspd::kinematics
