// Scene labels and their agreement with the Simbody trial (datagen/scene_labels.hpp).

#include "graspd/datagen/scene_labels.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "graspd/sim/clearance.hpp"

namespace graspd::datagen {
namespace {

const GripperConfig kGripper;

/// The table with a 4 x 4 x 12 cm box standing at the workspace centre.
sim::TabletopScene standing_box() {
  sim::TabletopScene scene = sim::make_tabletop_scene(0, 1);
  sim::SceneObject box;
  box.shape = "box";
  box.mesh = sim::make_box({0.04f, 0.04f, 0.12f});
  box.T_world_object.translation() = Eigen::Vector3f(static_cast<float>(scene.workspace_centre.x()), 0,
                                                     static_cast<float>(scene.table_height) + 0.06f);
  box.id = 2;
  scene.objects.push_back(box);
  return scene;
}

TEST(SceneLabels, EveryGraspIsLabelledAndTheTrialConfirmsThePositives) {
  const sim::TabletopScene scene = standing_box();
  LabelConfig cfg;
  cfg.antipodal.max_grasps = 8;
  cfg.physics_share = 1;  // try every label in physics
  const SceneLabels labels = label_scene(scene, kGripper, cfg, 5);
  ASSERT_EQ(labels.grasps.size(), 8u);
  ASSERT_GT(labels.positives(), 0);
  const sim::GraspClearance clearance(scene, kGripper);
  const Eigen::Isometry3d T = scene.objects[0].T_world_object.cast<double>();
  for (const auto& g : labels.grasps) {
    EXPECT_EQ(g.object, 0u);
    EXPECT_EQ(g.hinges.clear.size(), 12u);
    // A positive's label pose is one the clearance check passes; a negative has none.
    if (g.positive()) {
      EXPECT_TRUE(clearance.check(0, g.pose(T, 12)).clear);
    }
    for (std::size_t k = 0; k < 12; ++k) EXPECT_EQ(g.hinges.clear[k], clearance.check(0, hinge_pose(g.grasp, T, static_cast<int>(k))).clear);
  }
  const PhysicsAgreement& p = labels.physics;
  EXPECT_EQ(p.tried() + p.overruns, 8);
  EXPECT_GT(p.positives_lifted, 0);  // a clear grasp on a standing box is one the gripper lifts
  EXPECT_GE(p.agreement(), 0.0);
  EXPECT_LE(p.agreement(), 1.0);
  EXPECT_DOUBLE_EQ(p.agreement(), static_cast<double>(p.positives_lifted + p.negatives - p.negatives_lifted) / p.tried());
}

TEST(SceneLabels, TheSameSeedGivesTheSameLabelsAndNoShareTriesNothing) {
  const sim::TabletopScene scene = standing_box();
  LabelConfig cfg;
  cfg.antipodal.max_grasps = 20;
  cfg.physics_share = 0;
  const SceneLabels a = label_scene(scene, kGripper, cfg, 9), b = label_scene(scene, kGripper, cfg, 9);
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (std::size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_EQ(a.grasps[i].grasp.contacts[0], b.grasps[i].grasp.contacts[0]);
    EXPECT_EQ(a.grasps[i].hinges.clear, b.grasps[i].hinges.clear);
  }
  EXPECT_EQ(a.physics.tried(), 0);
  EXPECT_EQ(a.physics.agreement(), 0);
  LabelConfig bad = cfg;
  bad.physics_share = 2;
  EXPECT_THROW(label_scene(scene, kGripper, bad, 1), std::invalid_argument);
  bad = cfg;
  bad.rotations = 0;
  EXPECT_THROW(label_scene(scene, kGripper, bad, 1), std::invalid_argument);
}

}  // namespace
}  // namespace graspd::datagen
