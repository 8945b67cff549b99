#include <random>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "arm_world.hpp"

namespace graspd::planner {
namespace {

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

  // The same voxel as the object between the fingers: ignored.
  ArmCollisionWorld::Box object;
  object.T_base_box = Eigen::Isometry3d(Eigen::Translation3d(c));
  object.size = Eigen::Vector3d::Constant(0.04);
  EXPECT_FALSE(world.collision(q, {{object}}));
  EXPECT_FALSE(world.motion_collision(r.robot.home, q, {{object}}));
  // Where the gripper check has checked the gripper, its links are not checked against the map.
  EXPECT_FALSE(world.collision(q, {{}, true}));
  EXPECT_TRUE(world.collision(q, {{}, false}));
  const auto on_the_way = world.motion_collision(r.robot.home, q);
  ASSERT_TRUE(on_the_way);
  EXPECT_GT(on_the_way->at, 0);
  EXPECT_LE(on_the_way->at, 1);
}

/// Configurations with the gripper somewhere over the table, many of them touching something.
std::vector<Eigen::VectorXd> reaching(const ShippedRobot& r, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> out;
  while (static_cast<int>(out.size()) < n) {
    const Eigen::VectorXd q = kinematics::random_configuration(r.robot.chain, rng);
    const Eigen::Vector3d tcp = r.robot.chain.forward(q).translation();
    if (tcp.x() > 0.35 && tcp.x() < 1.0 && std::abs(tcp.y()) < 0.5 && tcp.z() > 0.6 && tcp.z() < 1.3) out.push_back(q);
  }
  return out;
}

TEST(ArmCollisionWorld, AgreesWithEveryShapeAgainstEveryVoxel) {
  const ShippedRobot r = shipped();
  const octomap::OcTree map = clutter();
  const ArmCollisionWorld world(r.geometry, r.allowed, map, 0.002);
  const Reference reference(r, map, 0.002);
  int colliding = 0;
  for (const Eigen::VectorXd& q : reaching(r, 400, 11)) {
    const bool expected = reference.collides(q);
    ASSERT_EQ(world.collision(q).has_value(), expected) << q.transpose();
    colliding += expected;
  }
  // Both outcomes are exercised, many times.
  EXPECT_GT(colliding, 40);
  EXPECT_LT(colliding, 360);
}

TEST(ArmCollisionWorld, AFreeMotionTouchesNothingWhenCheckedAtAFinerStep) {
  const ShippedRobot r = shipped();
  const octomap::OcTree map = clutter();
  const ArmCollisionWorld world(r.geometry, r.allowed, map, 0.002);
  const Reference reference(r, map, 0.0);  // the voxels themselves, ungrown links
  const Reference grown(r, map, 0.002);    // what the world checks
  std::vector<Eigen::VectorXd> qs;         // free configurations over the table
  for (const Eigen::VectorXd& q : reaching(r, 400, 12)) {
    if (!world.collision(q)) qs.push_back(q);
  }
  ASSERT_GT(qs.size(), 40u);
  int free = 0, blocked = 0;
  for (size_t k = 0; k + 1 < qs.size() && k < 40; k += 2) {
    const Eigen::VectorXd& a = qs[k];
    const Eigen::VectorXd b = a + 0.4 * (qs[k + 1] - a);  // long enough to pass obstacles, short enough to miss some
    int checks = 0;
    const auto hit = world.motion_collision(a, b, {}, &checks);
    if (hit) {
      ++blocked;
      EXPECT_TRUE(grown.collides(a + hit->at * (b - a))) << "a contact the reference does not see";
      continue;
    }
    ++free;
    // At most 2 mm between reference checks for any point of the robot (the world steps 4 mm near
    // obstacles, farther where they are far).
    const int steps = reference_steps(r, a, b);
    EXPECT_LT(checks, steps) << "the clearance steps are no longer than the reference's";
    for (int s = 0; s <= steps; ++s) {
      ASSERT_FALSE(reference.collides(a + (static_cast<double>(s) / steps) * (b - a)))
          << "the motion passes through something at " << static_cast<double>(s) / steps;
    }
  }
  EXPECT_GT(free, 5);
  EXPECT_GT(blocked, 5);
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
