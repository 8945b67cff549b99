#pragma once
/// @file
/// The robot arm's collision world (issue 11): the robot's links (their URDF shapes, grown by a
/// margin) against the frame's OctoMap through FCL's octree, and against each other through the
/// allowed-collision matrix. FCL 0.7's octree distances are wrong for boxes, so this asks
/// collision only, and its broad phase takes the whole tree's extent, so the tree is cropped to the
/// arm's reach first (NOTES.md). The fast gripper check (grasp_checker.hpp) stays the prefilter.

#include <memory>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "graspd/kinematics/robot_geometry.hpp"

namespace octomap {
class OcTree;
}

namespace graspd::planner {

class ArmCollisionWorld {
 public:
  /// `map` is the frame's OctoMap in the planning group's base frame (graspd's base frame); its
  /// occupied voxels farther than the arm's reach from the chain's root are left out, and so are
  /// those whose centres lie in one of `ignore`'s boxes (at the grasp: what lies between the fingers
  /// is the object, not an obstacle). The geometry and the matrix must outlive the world.
  struct Box {
    Eigen::Isometry3d T_base_box = Eigen::Isometry3d::Identity();
    Eigen::Vector3d size = Eigen::Vector3d::Zero();
  };
  ArmCollisionWorld(const kinematics::RobotGeometry& robot, const kinematics::AllowedCollisions& allowed,
                    const octomap::OcTree& map, double margin, const std::vector<Box>& ignore = {});
  ~ArmCollisionWorld();
  ArmCollisionWorld(ArmCollisionWorld&&) noexcept;
  ArmCollisionWorld& operator=(ArmCollisionWorld&&) noexcept;

  /// What touches at q (the planning group's joints): a link and another link, or a link and "the
  /// map"; nullopt when nothing does.
  struct Contact {
    std::string link, other;
  };
  std::optional<Contact> collision(const Eigen::VectorXd& q) const;

  /// Occupied voxels kept (within reach, outside the ignored boxes).
  size_t voxels() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::planner
