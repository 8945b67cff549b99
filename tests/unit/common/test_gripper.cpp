// The one gripper model (common/gripper.hpp) with the default GripperConfig: its boxes, the
// opening it approaches with, and the sampled motion. The proposer, the planner and the grasp
// trial all build on these numbers.
#include <gtest/gtest.h>

#include "graspd/common/gripper.hpp"

namespace graspd {
namespace {

// Defaults: max opening 8 cm, fingers 1 x 2 x 5 cm reaching 1 cm past the TCP, palm 3 cm deep and
// 5 cm wide behind the finger roots (z = -4 cm).
TEST(GripperGeometry, OpenLayout) {
  const GripperConfig g;
  const GripperGeometry m = GripperGeometry::approaching(g);
  EXPECT_DOUBLE_EQ(m.opening, 0.08);
  EXPECT_TRUE(m.near_finger.min.isApprox(Eigen::Vector3d(-0.05, -0.01, -0.04)));
  EXPECT_TRUE(m.near_finger.max.isApprox(Eigen::Vector3d(-0.04, 0.01, 0.01)));
  EXPECT_TRUE(m.far_finger.min.isApprox(Eigen::Vector3d(0.04, -0.01, -0.04)));
  EXPECT_TRUE(m.far_finger.max.isApprox(Eigen::Vector3d(0.05, 0.01, 0.01)));
  EXPECT_TRUE(m.palm.min.isApprox(Eigen::Vector3d(-0.05, -0.025, -0.07)));
  EXPECT_TRUE(m.palm.max.isApprox(Eigen::Vector3d(0.05, 0.025, -0.04)));
  EXPECT_TRUE(m.between.min.isApprox(Eigen::Vector3d(-0.04, -0.01, -0.04)));
  EXPECT_TRUE(m.between.max.isApprox(Eigen::Vector3d(0.04, 0.01, 0.01)));
  EXPECT_TRUE(m.far_finger.centre().isApprox(Eigen::Vector3d(0.045, 0, -0.015)));
  EXPECT_TRUE(m.far_finger.size().isApprox(Eigen::Vector3d(0.01, 0.02, 0.05)));
}

// A narrower opening moves the fingers in; the palm (the fully open gripper's) stays.
TEST(GripperGeometry, NarrowerOpeningMovesOnlyTheFingers) {
  const GripperConfig g;
  const GripperGeometry m = GripperGeometry::at_opening(g, 0.04);
  EXPECT_NEAR(m.near_finger.max.x(), -0.02, 1e-12);
  EXPECT_NEAR(m.far_finger.min.x(), 0.02, 1e-12);
  EXPECT_NEAR(m.palm.max.x(), 0.05, 1e-12);
}

// Closing onto a 4 cm grasp: the near finger sweeps from its open pad to the visible contact at
// x = -2 cm; the object takes the rest up to the far pad.
TEST(GripperGeometry, NearSweepAndHeldSplitTheSpaceBetweenThePads) {
  const GripperConfig g;
  const GripperGeometry m = GripperGeometry::at_opening(g, g.max_opening);
  const GripperBox sweep = m.near_sweep(0.04), held = m.held(0.04);
  EXPECT_NEAR(sweep.min.x(), -0.04, 1e-12);
  EXPECT_NEAR(sweep.max.x(), -0.02, 1e-12);
  EXPECT_NEAR(held.min.x(), -0.02, 1e-12);
  EXPECT_NEAR(held.max.x(), 0.04, 1e-12);
  EXPECT_NEAR(held.min.z(), m.between.min.z(), 1e-12);
  EXPECT_NEAR(held.max.z(), m.between.max.z(), 1e-12);
  EXPECT_NEAR(held.min.y(), -0.025, 1e-12);  // as wide as the palm: objects are wider than the fingers
  EXPECT_NEAR(held.max.y(), 0.025, 1e-12);
  const GripperBox grown = m.near_sweep(0.04, 0.005);
  EXPECT_NEAR(grown.min.y(), -0.015, 1e-12);  // grown across the finger only
  EXPECT_NEAR(grown.max.x(), -0.02, 1e-12);
  // Wider than the opening: nothing to sweep, all of it is the object.
  EXPECT_NEAR(m.near_sweep(0.2).max.x(), -0.04, 1e-12);
  EXPECT_NEAR(m.held(0.2).min.x(), -0.04, 1e-12);
}

TEST(GripperGeometry, ApproachOpeningIsMaxUnlessConfigured) {
  GripperConfig g;
  EXPECT_DOUBLE_EQ(approach_opening(g), 0.08);
  g.pregrasp_opening = 0.06;
  EXPECT_DOUBLE_EQ(approach_opening(g), 0.06);
  g.pregrasp_opening = 0.09;
  EXPECT_FALSE(g.validate().empty()) << "an approach opening wider than the gripper";
}

TEST(GripperBox, ContainsWithDilationAndInflates) {
  const GripperBox b{{0, 0, 0}, {1, 1, 1}};
  EXPECT_TRUE(b.contains({0.5, 0.5, 0.5}));
  EXPECT_FALSE(b.contains({1.05, 0.5, 0.5}));
  EXPECT_TRUE(b.contains({1.05, 0.5, 0.5}, 0.1));
  EXPECT_FALSE(b.contains({0.5, -0.2, 0.5}, 0.1));
  EXPECT_TRUE(b.inflated(0.1).contains({1.05, 0.5, -0.05}));
}

// Pre-grasp 10 cm back along the grasp's -z, approach in 1 cm steps; lift 7 cm up the base's +z.
TEST(GraspMotion, SamplesApproachAndLift) {
  const GripperConfig g;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();  // z -> base +x
  T.translation() = Eigen::Vector3d(0.5, 0, 0.1);
  const GraspMotion m = grasp_motion(g, T, 0.01);
  ASSERT_EQ(m.approach.size(), 10u);
  EXPECT_TRUE(m.approach.front().translation().isApprox(Eigen::Vector3d(0.4, 0, 0.1)));
  EXPECT_TRUE(m.approach.back().translation().isApprox(Eigen::Vector3d(0.49, 0, 0.1)));
  ASSERT_EQ(m.lift.size(), 7u);
  EXPECT_TRUE(m.lift.back().translation().isApprox(Eigen::Vector3d(0.5, 0, 0.17)));
  EXPECT_TRUE(m.lift.back().linear().isApprox(T.linear()));
}

}  // namespace
}  // namespace graspd
