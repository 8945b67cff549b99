#pragma once
/// @file
/// A robot description for graspd: a URDF and the YAML beside it that names the planning group
/// (base and tip links), the TCP in the tip's frame and the home posture (models/robots/).

#include <map>
#include <string>

#include "graspd/kinematics/chain.hpp"

namespace graspd::kinematics {

struct RobotDescription {
  std::string yaml_path;  ///< the description file
  std::string urdf_path;  ///< the URDF it names (relative paths are relative to the YAML)
  KinematicChain chain;   ///< the planning group
  Eigen::Isometry3d T_tip_tcp = Eigen::Isometry3d::Identity();  ///< the TCP in the tip link's frame
  Eigen::VectorXd home;   ///< the home posture of the chain's joints (chain order)
  /// rad/s^2 or m/s^2 per joint (chain order): YAML key max_acceleration, one number for every
  /// joint or a map of joint names with an optional 'default' (a URDF has no acceleration limits).
  Eigen::VectorXd max_acceleration;
  /// The allowed-collision cache (YAML key allowed_collisions; default: NAME.acm.yaml beside the
  /// description NAME.yaml).
  std::string allowed_collisions_path;
  /// The robot's camera (YAML key camera_frame, optional): a link below the planning group's base
  /// link, its frame the optical frame (z forward, x right, y down); empty: none named.
  std::string camera_frame;
};

/// The shipped robot's description: models/robots/tiago_like.yaml in graspd's data folder (paths.hpp).
std::string default_robot_path();

/// Reads a robot description (models/robots/tiago_like.yaml is the shipped one). Fails with the
/// reason: a missing file or key, a URDF the chain cannot be read from, a home posture that names a
/// joint not in the chain, lacks one, or leaves its limits.
tl::expected<RobotDescription, std::string> load_robot(const std::string& yaml_path);

/// The same robot with another base link for its chain (say the torso, to plan with the arm alone);
/// the home posture keeps the joints both chains share.
tl::expected<RobotDescription, std::string> with_base_link(const RobotDescription& robot, const std::string& base_link);

}  // namespace graspd::kinematics
