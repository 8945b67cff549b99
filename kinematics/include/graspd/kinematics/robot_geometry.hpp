#pragma once
/// @file
/// The robot's links as collision shapes (the URDF's boxes, cylinders and spheres), posed for a
/// configuration of the planning group, and its self-collision check with an allowed-collision
/// matrix computed by sampling, as MoveIt's setup assistant computes it, and cached beside the
/// robot description. FCL stays inside the implementation.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <tl/expected.hpp>

#include "graspd/kinematics/robot.hpp"

namespace fcl {
template <typename S>
class CollisionGeometry;
}

namespace graspd::kinematics {

/// One collision shape of a link.
struct LinkShape {
  enum class Kind { Box, Cylinder, Sphere };
  Kind kind = Kind::Box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< m: box sides; cylinder radius, length; sphere radius
  Eigen::Isometry3d T_link_shape = Eigen::Isometry3d::Identity();  ///< a cylinder's axis is its z
};

/// The shape as FCL geometry, grown by margin (m) on every side.
std::shared_ptr<fcl::CollisionGeometry<double>> fcl_geometry(const LinkShape& shape, double margin = 0);

/// A sphere in a link's frame.
struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0;
};
/// Spheres whose union holds the shape grown by margin on every side (a cheap bound on its
/// clearance: what no sphere touches, the shape does not touch): a box is cut along each side into
/// pieces about as long as its shortest side (at least a quarter of its longest), a cylinder along
/// its axis into pieces as long as its radius, one sphere around each piece.
std::vector<Sphere> covering_spheres(const LinkShape& shape, double margin = 0);
/// The radius of the smallest sphere about the shape's own origin that holds it grown by margin.
double bounding_radius(const LinkShape& shape, double margin = 0);

/// Why a pair of links is not checked against each other.
enum class AllowedReason {
  Adjacent,  ///< joined by a joint (links without shapes between them skipped)
  Default,   ///< in contact at the home posture (they are built touching)
  Always,    ///< in contact in (nearly) every sampled configuration
  Never,     ///< within 15 cm of each other in no sampled configuration: cannot touch
};
const char* to_string(AllowedReason reason);

/// Link pairs (names in alphabetical order) that self-collision does not check.
struct AllowedCollisions {
  std::map<std::pair<std::string, std::string>, AllowedReason> pairs;
  int samples = 0;         ///< configurations sampled to find them
  std::string urdf_fingerprint;  ///< of the URDF they were computed for
  bool allowed(const std::string& a, const std::string& b) const;
};

class RobotGeometry {
 public:
  /// The links with collision shapes of robot.urdf_path. Joints outside the planning group are
  /// held at 0 (clamped into their limits): the head looks ahead.
  static tl::expected<RobotGeometry, std::string> load(const RobotDescription& robot);
  ~RobotGeometry();
  RobotGeometry(RobotGeometry&&) noexcept;
  RobotGeometry& operator=(RobotGeometry&&) noexcept;

  /// The planning group these link poses are for.
  const KinematicChain& chain() const;
  /// The links that have collision shapes, in the URDF's order.
  const std::vector<std::string>& links() const;
  const std::vector<LinkShape>& shapes(size_t link) const;
  /// Every such link's pose in the planning group's base frame at q (the group's joints).
  std::vector<Eigen::Isometry3d> link_poses(const Eigen::VectorXd& q) const;

  /// Whether the link is the planning group's tip link or hangs below it (the gripper: palm and
  /// fingers).
  bool on_tool(size_t link) const;

  /// An upper bound on the speed of any point of link's shapes grown by margin, per unit speed of
  /// the planning group's joint `joint` (m/s per rad/s, or 1 for a prismatic joint); 0 when that
  /// joint does not move the link. Over a straight joint-space motion by dq, no point of the link
  /// moves farther than the sum over the joints of speed_bound * |dq_j|: the planner's motion
  /// checks step by that (a link with clearance c stays clear while it moves less than c).
  double speed_bound(size_t link, int joint, double margin = 0) const;

  /// Whether links a and b (indices into links()) touch at the poses given.
  bool links_collide(size_t a, size_t b, const std::vector<Eigen::Isometry3d>& poses) const;
  /// The distance between links a and b at the poses given (FCL's GJK between their shapes); 0 when
  /// they touch.
  double links_distance(size_t a, size_t b, const std::vector<Eigen::Isometry3d>& poses) const;
  /// The first pair of links that touch at q and are not allowed to, if any.
  std::optional<std::pair<std::string, std::string>> self_collision(const Eigen::VectorXd& q,
                                                                    const AllowedCollisions& allowed) const;
  /// The same at link poses from link_poses().
  std::optional<std::pair<std::string, std::string>> self_collision(const std::vector<Eigen::Isometry3d>& poses,
                                                                    const AllowedCollisions& allowed) const;

  /// Samples configurations uniformly within the joint limits (MoveIt's setup assistant: adjacent
  /// links, pairs touching at home, pairs touching in >= 95 % of the samples, pairs that come within
  /// 15 cm in none).
  AllowedCollisions compute_allowed_collisions(int samples, uint64_t seed) const;

 private:
  struct Impl;
  explicit RobotGeometry(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The allowed collisions cached at cache_path (YAML) when they were computed for this URDF (its
/// fingerprint), or computed (samples, seed 1) and written there; a cache that cannot be written is
/// not an error. error(): the cache is unreadable YAML.
tl::expected<AllowedCollisions, std::string> cached_allowed_collisions(const RobotGeometry& geometry,
                                                                       const RobotDescription& robot,
                                                                       const std::string& cache_path,
                                                                       int samples = 10000);

}  // namespace graspd::kinematics
