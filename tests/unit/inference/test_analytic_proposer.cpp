// The analytic proposer on exact renderings of known objects.
#include <cmath>

#include <gtest/gtest.h>

#include "graspd/config/config.hpp"
#include "graspd/inference/analytic_proposer.hpp"
#include "graspd/testing/scenes.hpp"

namespace graspd::inference {
namespace {

using testing::named_scene;
using testing::View;

struct Proposals {
  std::vector<GraspProposal> grasps;
  Eigen::Isometry3d T_base_camera;
};

Proposals propose(const std::string& scene, const View& view, double yaw = 0.35) {
  testing::Rendering r;
  const auto req = testing::make_request(named_scene(scene, yaw), view, &r);
  Config config;
  AnalyticProposer proposer(config.inference, config.gripper);
  DepthInput in;
  in.depth = r.depth.clone();
  for (auto& z : in.depth) if (z < config.perception.min_depth || z > config.perception.max_depth) z = NAN;
  in.camera = testing::thesis_camera();
  Proposals out{proposer.propose(in), req.camera.T_base_camera};
  for (auto& g : out.grasps) g.set_base_from_camera(out.T_base_camera);
  return out;
}

/// Box 5 x 7 x 10 cm standing at the origin with yaw; local axes in the base frame.
Eigen::Matrix3d box_axes(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

class BoxViews : public ::testing::TestWithParam<double> {};

TEST_P(BoxViews, BestGraspClosesAcrossAFittingFacePair) {
  const double yaw = 0.35;
  View view;
  view.theta = GetParam();
  const auto p = propose("box", view, yaw);
  ASSERT_FALSE(p.grasps.empty());
  const GraspProposal& best = p.grasps.front();
  const Eigen::Matrix3d axes = box_axes(yaw);
  const Eigen::Vector3d half(0.025, 0.035, 0.05);
  // TCP inside the box.
  const Eigen::Vector3d tcp_local = axes.transpose() * (best.T_base_grasp.translation() - Eigen::Vector3d(0, 0, 0.05));
  EXPECT_TRUE((tcp_local.cwiseAbs().array() <= half.array() + 1e-3).all()) << tcp_local.transpose();
  // Closing axis within 25 deg of a face normal whose face distance fits the gripper.
  const Eigen::Vector3d x = best.T_base_grasp.linear().col(0);
  const Eigen::Vector3d x_local = axes.transpose() * x;
  int axis;
  x_local.cwiseAbs().maxCoeff(&axis);
  const double angle = std::acos(std::min(1.0, std::abs(x_local[axis]))) * 180 / M_PI;
  EXPECT_LT(angle, 25.0);
  const double face_distance = 2 * half[axis];
  EXPECT_LT(face_distance, 0.08);
  EXPECT_NEAR(best.width, face_distance, 0.004);
  // Never from below the table: the approach does not point up.
  EXPECT_LE(best.T_base_grasp.linear().col(2).z(), 0.1);
}

INSTANTIATE_TEST_SUITE_P(AroundTheBox, BoxViews, ::testing::Values(0.0, 0.6, 1.5, 2.4, 3.5, 4.7));

TEST(AnalyticProposer, StandingCylinderClosesThroughItsAxis) {
  for (double theta : {0.2, 1.9, 4.0}) {
    View view;
    view.theta = theta;
    const auto p = propose("cylinder", view);
    ASSERT_FALSE(p.grasps.empty()) << theta;
    const GraspProposal& best = p.grasps.front();
    // Distance of the closing line (through the contact along x) from the vertical axis x=y=0.
    const Eigen::Vector3d c = best.contact_base, x = best.T_base_grasp.linear().col(0);
    const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d n = x.cross(axis);
    const double distance = n.norm() < 1e-6 ? Eigen::Vector2d(c.x(), c.y()).norm() : std::abs(c.dot(n.normalized()));
    EXPECT_LT(distance, 0.015) << theta;
    // The back half is never seen: the width comes from the rim and may fall short of the
    // diameter, never beyond it.
    EXPECT_GT(best.width, 0.04) << theta;
    EXPECT_LT(best.width, 0.065) << theta;
  }
}

TEST(AnalyticProposer, NothingOnABoxWiderThanTheGripperNorOnTheTable) {
  for (double theta : {0.3, 2.0, 4.2}) {
    View view;
    view.theta = theta;
    EXPECT_TRUE(propose("wide-box", view).grasps.empty()) << theta;
  }
  EXPECT_TRUE(propose("empty", View{}).grasps.empty());
}

TEST(AnalyticProposer, TargetMaskRestrictsContacts) {
  testing::Rendering r;
  testing::make_request(named_scene("box"), View{}, &r);
  Config config;
  AnalyticProposer proposer(config.inference, config.gripper);
  DepthInput in;
  in.depth = r.depth.clone();
  in.camera = testing::thesis_camera();
  in.target = cv::Mat1b::zeros(r.depth.size());
  in.target(cv::Rect(0, 0, 100, 100)).setTo(255);  // a corner with only table in it
  EXPECT_TRUE(proposer.propose(in).empty());
  in.target = (r.mask == 2);
  const auto grasps = proposer.propose(in);
  ASSERT_FALSE(grasps.empty());
  for (const auto& g : grasps) EXPECT_EQ(r.mask(g.v, g.u), 2);
}

TEST(SurfaceMaps, NormalsOfAPlaneFaceTheCamera) {
  const cv::Mat1f depth(100, 100, 0.5f);
  PinholeCamera cam = testing::thesis_camera();
  cam.width = cam.height = 100;
  cam.cx = cam.cy = 50;
  const SurfaceMaps maps = compute_surface_maps(depth, cam, 3, 0.01);
  const cv::Vec3f n = maps.normals(50, 50);
  EXPECT_NEAR(n[2], -1.0, 1e-5);
  EXPECT_TRUE(std::isnan(maps.normals(0, 0)[0]));  // stencil leaves the image
}

}  // namespace
}  // namespace graspd::inference
