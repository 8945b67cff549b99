// The data generator's clearance labels: a grasp's rotations about its closing axis against the
// scene (sim/clearance.hpp, datagen/hinge.hpp), with the grasp trial's gripper model.

#include "graspd/datagen/hinge.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "graspd/sim/grasp_trial.hpp"

namespace graspd::datagen {
namespace {

constexpr float kSide = 0.04f, kHeight = 0.12f;
const GripperConfig kGripper;

/// The table of make_tabletop_scene with a 4 x 4 x 12 cm box standing at the workspace centre,
/// and optionally a second one `neighbour_gap` m beside it along +y.
sim::TabletopScene box_scene(double neighbour_gap = -1) {
  sim::TabletopScene scene = sim::make_tabletop_scene(0, 1);
  const auto add = [&](float y, uint16_t id) {
    sim::SceneObject box;
    box.shape = "box";
    box.mesh = sim::make_box({kSide, kSide, kHeight});
    box.T_world_object.translation() =
        Eigen::Vector3f(static_cast<float>(scene.workspace_centre.x()), y,
                        static_cast<float>(scene.table_height) + 0.5f * kHeight);
    box.id = id;
    scene.objects.push_back(box);
  };
  add(0, 2);
  if (neighbour_gap >= 0) add(kSide + static_cast<float>(neighbour_gap), 3);
  return scene;
}

/// An antipodal grasp across the box's x faces at height `z` above its centre (object frame).
AntipodalGrasp across_x(double z) {
  AntipodalGrasp g;
  g.contacts[0] = Eigen::Vector3d(-0.5 * kSide, 0, z);
  g.contacts[1] = Eigen::Vector3d(0.5 * kSide, 0, z);
  g.normals[0] = -Eigen::Vector3d::UnitX();
  g.normals[1] = Eigen::Vector3d::UnitX();
  g.axis = Eigen::Vector3d::UnitX();
  g.width = kSide;
  g.quality = 1;
  return g;
}

Eigen::Isometry3d pose_of(const sim::TabletopScene& scene, std::size_t i) {
  return scene.objects[i].T_world_object.cast<double>();
}

TEST(HingePose, RotationZeroApproachesFromAboveAndTheRestTurnAboutTheAxis) {
  const AntipodalGrasp g = across_x(0.03);
  const Eigen::Isometry3d T_wo(Eigen::Translation3d(1, 2, 3));
  const Eigen::Isometry3d top = hinge_pose(g, T_wo, 0);
  EXPECT_TRUE(top.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE(top.linear().col(0).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE(top.translation().isApprox(Eigen::Vector3d(1, 2, 3.03), 1e-12));
  EXPECT_NEAR(top.linear().determinant(), 1, 1e-12);
  // A quarter turn approaches horizontally, half a turn from below.
  EXPECT_NEAR(std::abs(hinge_pose(g, T_wo, 3).linear().col(2).z()), 0, 1e-12);
  EXPECT_TRUE(hinge_pose(g, T_wo, 6).linear().col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  // A vertical closing axis still gets a proper frame.
  AntipodalGrasp vertical = g;
  vertical.axis = Eigen::Vector3d::UnitZ();
  const Eigen::Isometry3d v = hinge_pose(vertical, T_wo, 0);
  EXPECT_NEAR(v.linear().determinant(), 1, 1e-12);
  EXPECT_NEAR(v.linear().col(2).dot(Eigen::Vector3d::UnitZ()), 0, 1e-12);
}

TEST(HingeLabels, AStandingBoxIsClearFromAboveAndTheSidesButNotThroughTheTable) {
  const sim::TabletopScene scene = box_scene();
  const sim::GraspClearance clearance(scene, kGripper);
  // 3 cm below the top: from above the fingers reach 4 cm down the box; from the side they
  // reach 6 cm across it; from below they would come up through the table.
  const HingeLabel label = label_hinges(clearance, 0, across_x(0.5 * kHeight - 0.03), pose_of(scene, 0));
  ASSERT_EQ(label.clear.size(), 12u);
  EXPECT_TRUE(label.clear[0]) << label.blocker[0];
  EXPECT_TRUE(label.clear[3]) << label.blocker[3];
  EXPECT_TRUE(label.clear[9]) << label.blocker[9];
  EXPECT_FALSE(label.clear[6]);
  EXPECT_NE(label.blocker[6].find("the table"), std::string::npos) << label.blocker[6];
  ASSERT_TRUE(label.any());
  EXPECT_EQ(label.orientations.front(), 0);  // the middle of the one run, from above
  EXPECT_EQ(label.orientations.size(), 1u);
}

TEST(HingeLabels, TheSameChecksAsTheTrialRefuseShiftedTurnedAndCrowdedCopies) {
  const sim::TabletopScene scene = box_scene();
  const sim::GraspClearance clearance(scene, kGripper);
  const Eigen::Isometry3d T_wo = pose_of(scene, 0);
  const AntipodalGrasp good = across_x(0.5 * kHeight - 0.03);
  const Eigen::Isometry3d top = hinge_pose(good, T_wo, 0);
  ASSERT_TRUE(clearance.check(0, top).clear);
  // The trial agrees on the pre-checks: the same pose reaches physics and is lifted.
  const sim::TrialResult trial = sim::run_grasp_trial(scene, top, kSide, kGripper, sim::TrialConfig{});
  EXPECT_EQ(trial.outcome, sim::TrialOutcome::Success) << trial.detail;

  // Shifted 5 cm along the closing axis: a finger comes down on the box.
  Eigen::Isometry3d shifted = top;
  shifted.translation().x() += 0.05;
  const auto s = clearance.check(0, shifted);
  EXPECT_FALSE(s.clear);
  EXPECT_NE(s.blocker.find("box 2"), std::string::npos) << s.blocker;
  // Turned a quarter about the grasp's y axis: closing vertically, a finger goes into the box.
  Eigen::Isometry3d turned = top;
  turned.linear() = top.linear() * Eigen::AngleAxisd(0.5 * 3.14159265358979323846, Eigen::Vector3d::UnitY());
  EXPECT_NE(clearance.check(0, turned).blocker.find("box 2"), std::string::npos) << clearance.check(0, turned).blocker;
  // Too deep: the palm meets the box's top.
  const auto deep = clearance.check(0, hinge_pose(across_x(0.5 * kHeight - 0.05), T_wo, 0));
  EXPECT_FALSE(deep.clear);
  // Beside the box, nothing between the fingers.
  Eigen::Isometry3d beside = top;
  beside.translation().y() += 0.2;
  EXPECT_NE(clearance.check(0, beside).blocker.find("not between the fingers"), std::string::npos);
  // A neighbour 1 cm away blocks the side it stands on, not the others.
  const sim::TabletopScene crowded = box_scene(0.01);
  const sim::GraspClearance crowded_clearance(crowded, kGripper);
  // Closing along x, the fingers' width (y) faces the neighbour: approaching from +y hits it.
  const HingeLabel label = label_hinges(crowded_clearance, 0, good, pose_of(crowded, 0));
  int blocked_by_neighbour = 0;
  for (std::size_t k = 0; k < label.clear.size(); ++k) blocked_by_neighbour += label.blocker[k].find("box 3") != std::string::npos;
  EXPECT_GT(blocked_by_neighbour, 0);
  EXPECT_TRUE(label.clear[0]) << label.blocker[0];
  EXPECT_THROW(crowded_clearance.check(5, top), std::out_of_range);
}

TEST(HingeLabels, TheWidestRunWinsAndItsMiddleIsTheLabel) {
  // A box lying flat (12 cm along x), grasped across y near one end: from above and from the
  // free end's side the gripper is clear, from below never.
  sim::TabletopScene scene = sim::make_tabletop_scene(0, 1);
  sim::SceneObject box;
  box.shape = "box";
  box.mesh = sim::make_box({kHeight, kSide, kSide});
  box.T_world_object.translation() = Eigen::Vector3f(static_cast<float>(scene.workspace_centre.x()), 0,
                                                     static_cast<float>(scene.table_height) + 0.5f * kSide);
  box.id = 2;
  scene.objects.push_back(box);
  const sim::GraspClearance clearance(scene, kGripper);
  AntipodalGrasp g;
  g.contacts[0] = Eigen::Vector3d(0.5 * kHeight - 0.02, -0.5 * kSide, 0);
  g.contacts[1] = Eigen::Vector3d(0.5 * kHeight - 0.02, 0.5 * kSide, 0);
  g.axis = Eigen::Vector3d::UnitY();
  g.width = kSide;
  const HingeLabel label = label_hinges(clearance, 0, g, pose_of(scene, 0));
  ASSERT_TRUE(label.any());
  // Every orientation reported is clear, and the first is the middle of the longest clear run.
  for (const int k : label.orientations) EXPECT_TRUE(label.clear[static_cast<std::size_t>(k)]);
  int longest = 0;
  for (int start = 0; start < 12; ++start) {
    int n = 0;
    while (n < 12 && label.clear[static_cast<std::size_t>((start + n) % 12)]) ++n;
    longest = std::max(longest, n);
  }
  const int first = label.orientations.front();
  int left = 0, right = 0;
  while (left < 12 && label.clear[static_cast<std::size_t>((first - left - 1 + 24) % 12)]) ++left;
  while (right < 12 && label.clear[static_cast<std::size_t>((first + right + 1) % 12)]) ++right;
  EXPECT_EQ(left + right + 1, longest);
  EXPECT_LE(std::abs(left - right), 1);
  EXPECT_FALSE(label.clear[6]);  // from below, through the table
}

}  // namespace
}  // namespace graspd::datagen
