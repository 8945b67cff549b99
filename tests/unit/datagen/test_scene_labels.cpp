// Scene labels and their agreement with the Simbody trial (datagen/scene_labels.hpp).

#include "graspd/datagen/scene_labels.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <stdexcept>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "graspd/datagen/image_labels.hpp"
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

TEST(ImageLabels, TheBoxsVisibleContactsArePositivesTheTableNegativeAndInvalidDepthUnlabelled) {
  const sim::TabletopScene scene = standing_box();
  LabelConfig cfg;
  cfg.antipodal.max_grasps = 60;
  cfg.physics_share = 0;
  const SceneLabels labels = label_scene(scene, kGripper, cfg, 5);
  ASSERT_GT(labels.positives(), 0);
  const PinholeCamera camera = sim::thesis_camera();
  const Eigen::Vector3d box = scene.objects[0].T_world_object.translation().cast<double>();
  const Eigen::Isometry3d T_wc = sim::camera_on_sphere(box, 0.6, 50 * 3.14159265358979323846 / 180, 0.3);
  const sim::RayCastScene rays = scene.ray_cast_scene();
  const sim::DepthImage rendered = rays.render(camera, T_wc);
  cv::Mat1f input = rendered.depth.clone();
  const cv::Rect blind(0, 0, 160, 120);
  input(blind).setTo(std::numeric_limits<float>::quiet_NaN());
  const ImageLabels out = project_labels(labels, scene.objects, rays, rendered, input, camera, T_wc, 12);
  EXPECT_GT(out.visible, 0);
  ASSERT_GT(out.positives, 0);
  int table_negatives = 0, positives = 0, facing = 0;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const auto label = static_cast<PixelLabel>(out.label(v, u));
      if (blind.contains(cv::Point(u, v)) || rendered.mask(v, u) == 0) {
        EXPECT_EQ(label, PixelLabel::Unlabelled);
        continue;
      }
      if (rendered.mask(v, u) == 1) {
        EXPECT_EQ(label, PixelLabel::Negative);
        ++table_negatives;
        continue;
      }
      if (label != PixelLabel::Positive) continue;
      const cv::Vec4f q = out.orientation(v, u);
      const Eigen::Matrix3d R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
      EXPECT_NEAR(std::hypot(std::hypot(q[0], q[1]), std::hypot(q[2], q[3])), 1, 1e-5);
      EXPECT_GT(out.width(v, u), 0);
      EXPECT_LE(out.width(v, u), kGripper.max_opening);
      ++positives;
      facing += R.col(2).z() > 0;  // approaching away from the camera, as it sees the contact
      // x runs from the visible contact to the other one, which is no nearer the camera.
      const Eigen::Vector3d contact = camera.deproject(u, v, rendered.depth(v, u));
      EXPECT_GE((contact + out.width(v, u) * R.col(0)).norm(), contact.norm() - 0.01);
    }
  }
  EXPECT_GT(table_negatives, 1000);
  EXPECT_EQ(positives, out.positives);
  // The orientation nearest the optical axis is chosen: most positives approach from the camera's side.
  EXPECT_GT(facing, 0.8 * positives) << facing << " of " << positives;
  EXPECT_THROW(project_labels(labels, scene.objects, rays, rendered, cv::Mat1f(10, 10, 0.5f), camera, T_wc, 12),
               std::invalid_argument);

  // The picture: positives green to yellow by quality, negatives red, invalid depth black.
  const cv::Mat3b picture = draw_labels(input, out, camera);
  ASSERT_EQ(picture.size(), input.size());
  if (const char* dir = std::getenv("GRASPD_TEST_PICTURES")) cv::imwrite(std::string(dir) + "/image_labels.png", picture);
  EXPECT_EQ(picture(10, 10), cv::Vec3b(0, 0, 0));
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      if (static_cast<PixelLabel>(out.label(v, u)) == PixelLabel::Positive) {
        EXPECT_EQ(picture(v, u)[1], 255);
      }
    }
  }
  int reddish = 0, negatives = 0;
  for (int v = 0; v < camera.height; v += 7) {
    for (int u = 0; u < camera.width; u += 7) {
      if (static_cast<PixelLabel>(out.label(v, u)) != PixelLabel::Negative) continue;
      ++negatives;
      reddish += picture(v, u)[2] > picture(v, u)[1] + 50;
    }
  }
  EXPECT_GT(reddish, 0.9 * negatives);
}

}  // namespace
}  // namespace graspd::datagen
