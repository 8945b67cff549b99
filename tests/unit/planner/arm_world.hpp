#pragma once
/// @file
/// The shipped robot, voxel scenes and a reference collision check (every link shape against
/// every voxel box, none of the world's shortcuts) for the arm collision and planning tests.

#include <algorithm>
#include <cmath>
#include <vector>

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "graspd/kinematics/robot_geometry.hpp"
#include "graspd/planner/arm_collision.hpp"

namespace graspd::planner {

struct ShippedRobot {
  kinematics::RobotDescription robot;
  kinematics::RobotGeometry geometry;
  kinematics::AllowedCollisions allowed;
};

inline ShippedRobot shipped() {
  auto robot = kinematics::load_robot(kinematics::default_robot_path());
  EXPECT_TRUE(robot) << robot.error();
  auto geometry = kinematics::RobotGeometry::load(*robot);
  EXPECT_TRUE(geometry) << geometry.error();
  auto allowed = geometry->compute_allowed_collisions(2000, 1);
  return {std::move(*robot), std::move(*geometry), std::move(allowed)};
}

/// Marks the 1 cm voxels of an axis-aligned block occupied.
inline void fill(octomap::OcTree& map, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  for (double x = lo.x(); x <= hi.x(); x += 0.01) {
    for (double y = lo.y(); y <= hi.y(); y += 0.01) {
      for (double z = lo.z(); z <= hi.z(); z += 0.01) map.updateNode(x, y, z, true);
    }
  }
}

/// A table in front of the robot with a box and a post on it, and a shelf board above: the
/// voxels a tabletop frame gives, for checks against a reference.
inline octomap::OcTree clutter() {
  octomap::OcTree map(0.01);
  fill(map, Eigen::Vector3d(0.45, -0.45, 0.70), Eigen::Vector3d(1.0, 0.45, 0.71));   // table top
  fill(map, Eigen::Vector3d(0.60, -0.03, 0.72), Eigen::Vector3d(0.65, 0.03, 0.80));  // a box
  fill(map, Eigen::Vector3d(0.50, 0.20, 0.72), Eigen::Vector3d(0.52, 0.22, 1.10));   // a thin post
  fill(map, Eigen::Vector3d(0.45, -0.45, 1.20), Eigen::Vector3d(0.80, 0.45, 1.21));  // a board above
  return map;
}

/// Every link shape (grown by margin) against every voxel box, and self-collision: no spheres,
/// no k-d tree, nothing of the world's shortcuts.
struct Reference {
  const ShippedRobot& r;
  std::vector<Eigen::Vector3d> voxels;
  double margin;
  Reference(const ShippedRobot& robot, const octomap::OcTree& map, double m) : r(robot), margin(m) {
    // Every voxel at the map's resolution: OctoMap merges eight occupied siblings into one leaf.
    octomap::OcTree expanded(map);
    expanded.expand();
    for (auto it = expanded.begin_leafs(); it != expanded.end_leafs(); ++it) {
      if (expanded.isNodeOccupied(*it)) voxels.emplace_back(it.getX(), it.getY(), it.getZ());
    }
  }
  /// Voxels whose centres lie in an ignored box are not obstacles.
  bool collides(const Eigen::VectorXd& q, const std::vector<ArmCollisionWorld::Box>& ignore = {}) const {
    if (r.geometry.self_collision(q, r.allowed)) return true;
    const auto poses = r.geometry.link_poses(q);
    const fcl::Boxd voxel(0.01, 0.01, 0.01);
    for (size_t i = 0; i < poses.size(); ++i) {
      for (const auto& s : r.geometry.shapes(i)) {
        const auto shape = kinematics::fcl_geometry(s, margin);
        const Eigen::Isometry3d T = poses[i] * s.T_link_shape;
        const double reach = kinematics::bounding_radius(s, margin) + 0.01;
        for (const Eigen::Vector3d& v : voxels) {
          if ((v - T.translation()).norm() > reach) continue;
          bool ignored = false;
          for (const auto& box : ignore) ignored = ignored || box.contains(v);
          if (ignored) continue;
          fcl::CollisionRequestd request;
          fcl::CollisionResultd result;
          fcl::collide(shape.get(), T, &voxel, Eigen::Isometry3d(Eigen::Translation3d(v)), request, result);
          if (result.isCollision()) return true;
        }
      }
    }
    return false;
  }
};

/// Steps of the straight motion a -> b at which no point of the robot moves more than `step` (m)
/// between two of them.
inline int reference_steps(const ShippedRobot& r, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                           double step = 0.002) {
  double travel = 0;
  for (size_t i = 0; i < r.geometry.links().size(); ++i) {
    double d = 0;
    for (int j = 0; j < r.robot.chain.dof(); ++j) d += r.geometry.speed_bound(i, j) * std::abs(b[j] - a[j]);
    travel = std::max(travel, d);
  }
  return std::max(1, static_cast<int>(std::ceil(travel / step)));
}

}  // namespace graspd::planner
