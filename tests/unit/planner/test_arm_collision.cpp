#include <random>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "graspd/kinematics/robot_geometry.hpp"
#include "graspd/planner/arm_collision.hpp"

namespace graspd::planner {
namespace {

struct ShippedRobot {
  kinematics::RobotDescription robot;
  kinematics::RobotGeometry geometry;
  kinematics::AllowedCollisions allowed;
};

ShippedRobot shipped() {
  auto robot = kinematics::load_robot(kinematics::default_robot_path());
  EXPECT_TRUE(robot) << robot.error();
  auto geometry = kinematics::RobotGeometry::load(*robot);
  EXPECT_TRUE(geometry) << geometry.error();
  auto allowed = geometry->compute_allowed_collisions(2000, 1);
  return {std::move(*robot), std::move(*geometry), std::move(allowed)};
}

/// Marks the 1 cm voxels of an axis-aligned block occupied.
void fill(octomap::OcTree& map, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  for (double x = lo.x(); x <= hi.x(); x += 0.01) {
    for (double y = lo.y(); y <= hi.y(); y += 0.01) {
      for (double z = lo.z(); z <= hi.z(); z += 0.01) map.updateNode(x, y, z, true);
    }
  }
}

TEST(ArmCollisionWorld, TheGripperInsideVoxelsCollidesUnlessTheyAreTheObject) {
  const ShippedRobot r = shipped();
  const auto& links = r.geometry.links();
  const size_t gripper = static_cast<size_t>(std::find(links.begin(), links.end(), "gripper_link") - links.begin());
  // A posture with the arm stretched forward and nothing touching itself.
  Eigen::VectorXd q = r.robot.home;
  q << 0.2, 1.5, 0.0, 0.0, 0.3, 0.0, 0.0, 0.0;
  ASSERT_FALSE(r.geometry.self_collision(q, r.allowed));
  // A point inside the palm's end, past the wrist's radius along the closing axis.
  const Eigen::Isometry3d T_palm = r.geometry.link_poses(q)[gripper] * Eigen::Translation3d(0.04, 0, 0.025);

  octomap::OcTree map(0.01);
  const Eigen::Vector3d c = T_palm.translation();
  map.updateNode(c.x(), c.y(), c.z(), true);                                   // one voxel in the palm
  fill(map, Eigen::Vector3d(3.0, 0, 1.0), Eigen::Vector3d(3.05, 0.05, 1.05));  // a block out of reach
  const ArmCollisionWorld world(r.geometry, r.allowed, map, 0.002);
  EXPECT_EQ(world.voxels(), 1u);  // the block at 3 m is cropped away
  const auto hit = world.collision(q);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->link, "gripper_link");
  EXPECT_EQ(hit->other, "the map");
  EXPECT_FALSE(world.collision(r.robot.home)) << "the tucked arm is nowhere near the block";

  // The same block as the object between the fingers: ignored.
  ArmCollisionWorld::Box object;
  object.T_base_box = Eigen::Isometry3d(Eigen::Translation3d(c));
  object.size = Eigen::Vector3d::Constant(0.04);
  const ArmCollisionWorld holding(r.geometry, r.allowed, map, 0.002, {object});
  EXPECT_FALSE(holding.collision(q));
}

TEST(ArmCollisionWorld, ReportsSelfCollisionWithTheLinksThatTouch) {
  const ShippedRobot r = shipped();
  const octomap::OcTree empty(0.01);
  const ArmCollisionWorld world(r.geometry, r.allowed, empty, 0.0);
  EXPECT_EQ(world.voxels(), 0u);
  std::mt19937_64 rng(3);
  int found = 0;
  for (int k = 0; k < 200 && found < 5; ++k) {
    const Eigen::VectorXd q = kinematics::random_configuration(r.robot.chain, rng);
    const auto self = r.geometry.self_collision(q, r.allowed);
    const auto hit = world.collision(q);
    ASSERT_EQ(self.has_value(), hit.has_value());
    if (!hit) continue;
    ++found;
    EXPECT_EQ(hit->link, self->first);
    EXPECT_EQ(hit->other, self->second);
  }
  EXPECT_EQ(found, 5);
}

}  // namespace
}  // namespace graspd::planner
