#pragma once
/// @file
/// A serial kinematic chain read from a URDF: forward kinematics and the geometric Jacobian of its
/// tip (with a TCP offset) in its base link's frame. The planner and the simulation share it;
/// it has no DDS and no URDF types in its interface.

#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <tl/expected.hpp>

namespace graspd::kinematics {

/// One moving joint of the chain, as the URDF gives it.
struct Joint {
  enum class Type { Revolute, Continuous, Prismatic };
  std::string name;
  Type type = Type::Revolute;
  /// The joint's frame in the previous moving joint's frame (or the base link's, for the first),
  /// fixed joints between them folded in.
  Eigen::Isometry3d T_previous_joint = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, in the joint's frame
  double lower = 0, upper = 0;  ///< rad or m; a continuous joint has -inf, +inf
  double max_velocity = 0;      ///< rad/s or m/s (URDF limit velocity)
  double max_effort = 0;        ///< N m or N
};

/// The chain from base_link to tip_link of a URDF, the TCP a fixed offset from the tip.
class KinematicChain {
 public:
  /// Reads the chain from a URDF file. Fails (with the reason) when the file does not parse, a link
  /// is missing, tip_link is not below base_link, or a joint on the way is floating, planar or mimics
  /// another.
  static tl::expected<KinematicChain, std::string> from_urdf_file(const std::string& urdf_path,
                                                                  const std::string& base_link,
                                                                  const std::string& tip_link,
                                                                  const Eigen::Isometry3d& T_tip_tcp);
  /// The same from the URDF's text.
  static tl::expected<KinematicChain, std::string> from_urdf_string(const std::string& urdf_xml,
                                                                    const std::string& base_link,
                                                                    const std::string& tip_link,
                                                                    const Eigen::Isometry3d& T_tip_tcp);

  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<Joint>& joints() const { return joints_; }
  std::vector<std::string> joint_names() const;
  const std::string& base_link() const { return base_link_; }
  const std::string& tip_link() const { return tip_link_; }

  /// The TCP in the base link's frame at joint positions q (dof() values).
  Eigen::Isometry3d forward(const Eigen::VectorXd& q) const;
  /// forward(q) and the 6 x dof() geometric Jacobian of the TCP, linear rows first, in the base
  /// link's frame.
  Eigen::Isometry3d forward(const Eigen::VectorXd& q, Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian) const;

  /// Whether every q_i lies within its joint's limits (tolerance in rad or m).
  bool within_limits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;
  /// q with every position clamped into its joint's limits.
  Eigen::VectorXd clamped(Eigen::VectorXd q) const;
  /// The middle of every joint's range (0 for a continuous joint).
  Eigen::VectorXd middle() const;

  /// An upper bound on how far the TCP can be from the first joint's origin: the lengths of every
  /// fixed offset after it plus every prismatic joint's travel. A pose farther than this is out of
  /// reach whatever the joints do.
  double reach() const { return reach_; }
  /// The first joint's origin in the base link's frame (it does not move with q).
  Eigen::Vector3d root() const;

 private:
  KinematicChain(std::string base_link, std::string tip_link, std::vector<Joint> joints,
                 const Eigen::Isometry3d& T_last_tcp);

  std::string base_link_, tip_link_;
  std::vector<Joint> joints_;
  Eigen::Isometry3d T_last_tcp_ = Eigen::Isometry3d::Identity();  ///< the TCP in the last joint's frame
  double reach_ = 0;
};

/// Joint positions drawn uniformly within the chain's limits (a continuous joint: -pi..pi).
Eigen::VectorXd random_configuration(const KinematicChain& chain, std::mt19937_64& rng);

}  // namespace graspd::kinematics
