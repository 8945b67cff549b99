// A proposed grasp refined against the depth it came from (inference/refinement.hpp), on exact
// renderings of a box.
#include <cmath>

#include <gtest/gtest.h>

#include "graspd/config/config.hpp"
#include "graspd/inference/gpnet_proposer.hpp"
#include "graspd/inference/refinement.hpp"
#include "graspd/testing/scenes.hpp"

namespace graspd::inference {
namespace {

double degrees_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / M_PI;
}

/// The 5 x 7 x 10 cm box of the test scenes (yaw 0.35 rad) seen from the default view, and the
/// side face that faces the camera most.
struct BoxFrame {
  testing::Rendering rendering;
  PinholeCamera camera = testing::thesis_camera();
  Eigen::Isometry3d T_base_camera;
  Eigen::Vector3d normal_camera;  ///< the face's outward normal
  int u = 0, v = 0;               ///< the pixel of the face's centre
  Eigen::Vector3d contact;        ///< the point seen there

  BoxFrame() {
    const double yaw = 0.35;
    const auto req = testing::make_request(testing::named_scene("box", yaw), testing::View{}, &rendering);
    T_base_camera = req.camera.T_base_camera;
    const Eigen::Matrix3d axes = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d half(0.025, 0.035, 0.05), centre(0, 0, 0.05);
    const Eigen::Vector3d to_camera = T_base_camera.translation() - centre;
    double best = -1;
    for (int axis = 0; axis < 2; ++axis) {
      for (double sign : {-1.0, 1.0}) {
        const Eigen::Vector3d n = sign * axes.col(axis);
        if (n.dot(to_camera) <= best) continue;
        best = n.dot(to_camera);
        const Eigen::Vector3d face_centre = centre + half[axis] * n;
        const Eigen::Vector3d c = T_base_camera.inverse() * face_centre;
        const Eigen::Vector2d uv = camera.project(c);
        u = static_cast<int>(std::lround(uv.x()));
        v = static_cast<int>(std::lround(uv.y()));
        normal_camera = T_base_camera.linear().transpose() * n;
      }
    }
    contact = camera.deproject(u, v, rendering.depth(v, u));
  }

  /// A grasp at the face's centre closing into the box, its closing axis turned `turn_deg` about
  /// the vertical from the face's inward normal; approached from above.
  GraspProposal grasp_turned(double turn_deg) const {
    const Eigen::Matrix3d R_base_camera = T_base_camera.linear();
    const Eigen::Vector3d inward_base = -(R_base_camera * normal_camera);
    const Eigen::Vector3d x_base = Eigen::AngleAxisd(turn_deg * M_PI / 180, Eigen::Vector3d::UnitZ()) * inward_base;
    const Eigen::Vector3d z_base = -Eigen::Vector3d::UnitZ();
    Eigen::Matrix3d R;
    R << x_base, z_base.cross(x_base), z_base;
    GraspProposal g;
    g.u = u;
    g.v = v;
    g.contact_camera = contact;
    g.width = 0.06;
    g.T_camera_grasp.linear() = R_base_camera.transpose() * R;
    g.T_camera_grasp.translation() = contact + 0.5 * g.width * g.T_camera_grasp.linear().col(0);
    return g;
  }
};

TEST(Refinement, TheSurfaceAtAContactIsTheFacesPlane) {
  const BoxFrame f;
  ASSERT_TRUE(std::isfinite(f.rendering.depth(f.v, f.u)));
  const auto surface = fit_surface(f.rendering.depth, f.camera, f.u, f.v, f.contact, 0.006, 0.002, 8);
  ASSERT_TRUE(surface);
  EXPECT_LT(degrees_between(surface->normal, f.normal_camera), 1.0);
  EXPECT_LT(surface->rms, 0.001);
}

// The box's face seen 30 deg off by the proposer: refined, the grasp closes square to the face
// again, from the same contact, approached as near the proposer's approach as the new axis allows.
TEST(Refinement, AGraspThirtyDegreesOffABoxFaceIsTurnedBackWithinFive) {
  const BoxFrame f;
  const GraspProposal proposed = f.grasp_turned(30);
  ASSERT_NEAR(degrees_between(proposed.T_camera_grasp.linear().col(0), -f.normal_camera), 30, 0.5);
  const auto refined = refine_grasp(proposed, f.rendering.depth, f.camera, RefineConfig{}, 0.08);
  ASSERT_TRUE(refined);
  const Eigen::Matrix3d R = refined->grasp.T_camera_grasp.linear();
  EXPECT_LT(degrees_between(R.col(0), -f.normal_camera), 5.0);
  EXPECT_NEAR(refined->turn_rad * 180 / M_PI, 30, 5);
  EXPECT_TRUE(R.isUnitary(1e-9));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
  // The approach stays from above: the proposer's was square to the face's normal already.
  EXPECT_LT(degrees_between(R.col(2), proposed.T_camera_grasp.linear().col(2)), 1.0);
  // The contact stays on the face, near the proposer's; the TCP lies between it and the far one.
  const Eigen::Vector3d& contact = refined->grasp.contact_camera;
  EXPECT_LT((contact - proposed.contact_camera).norm(), RefineConfig{}.search_distance + 1e-9);
  EXPECT_NEAR((contact - f.contact).dot(f.normal_camera), 0, 0.001);
  EXPECT_TRUE(refined->grasp.T_camera_grasp.translation().isApprox(contact + 0.5 * refined->grasp.width * R.col(0)));
}

TEST(Refinement, AGraspTheSurfaceWouldTurnTooFarIsDropped) {
  const BoxFrame f;
  RefineConfig refine;
  refine.max_turn_deg = 20;
  EXPECT_TRUE(refine_grasp(f.grasp_turned(15), f.rendering.depth, f.camera, refine, 0.08));
  EXPECT_FALSE(refine_grasp(f.grasp_turned(30), f.rendering.depth, f.camera, refine, 0.08));
}

// Along a closing axis through the box away from the camera its far side is hidden; along one
// out of the face, the space in front of it is seen free at once.
TEST(Refinement, TheFarSideIsWhereTheDepthShowsFreeSpace) {
  const BoxFrame f;
  EXPECT_FALSE(seen_far_side(f.rendering.depth, f.camera, f.contact, -f.normal_camera, 0.08, 0.002, 0.002));
  const auto out = seen_far_side(f.rendering.depth, f.camera, f.contact, f.normal_camera, 0.08, 0.002, 0.002);
  ASSERT_TRUE(out);
  EXPECT_LE(*out, 0.004);
}

}  // namespace
}  // namespace graspd::inference

namespace graspd::inference {
namespace {

/// The angle between `x` (base frame) and the nearest of the box's face normals.
double degrees_off_a_face(const Eigen::Vector3d& x, double yaw) {
  const Eigen::Matrix3d axes = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double best = 180;
  for (int a = 0; a < 3; ++a) {
    const double d = degrees_between(x, axes.col(a));
    best = std::min({best, d, 180 - d});
  }
  return best;
}

// GP-net+'s grasps on the box close up to 44 deg off its faces (the shipped model, five views);
// refined, every one it keeps closes within 15 deg of a face normal, and it keeps some.
TEST(Refinement, TheShippedModelsGraspsOnABoxCloseSquareToAFaceOnceRefined) {
  const double yaw = 0.35;
  for (double theta : {0.0, 0.6, 1.2, 2.0, 3.0}) {
    testing::Rendering r;
    testing::View view;
    view.theta = theta;
    const auto req = testing::make_request(testing::named_scene("box", yaw), view, &r);
    Config config;
    config.inference.gpnet.refine.enabled = true;
    GpnetProposer proposer(config.inference, config.gripper);
    DepthInput in;
    in.depth = r.depth.clone();
    for (auto& z : in.depth) {
      if (z < config.perception.min_depth || z > config.perception.max_depth) z = NAN;
    }
    in.camera = testing::thesis_camera();
    std::vector<GraspProposal> grasps = proposer.propose(in);
    EXPECT_GE(grasps.size(), 3u) << "view theta " << theta;
    for (auto& g : grasps) {
      g.set_base_from_camera(req.camera.T_base_camera);
      EXPECT_LT(degrees_off_a_face(g.T_base_grasp.linear().col(0), yaw), 15.0) << "view theta " << theta;
    }
  }
}

}  // namespace
}  // namespace graspd::inference
