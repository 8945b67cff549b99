// Collision checks of the gripper model against hand-made OctoMaps (planner/grasp_checker.hpp),
// with the default gripper and planner configuration.
//
// Geometry used throughout (the open gripper of common/gripper.hpp: opening 0.08, width 0.04,
// margin 0.005; grasp frame, metres):
//   near finger x [-0.055, -0.035], far finger x [0.035, 0.055], both y +-0.015, z [-0.045, 0.015]
//   palm x +-0.055, y +-0.03, z [-0.075, -0.035]
//   the object (held): x [-0.02, 0.04], y +-0.025 (the palm's width), z [-0.04, 0.01]
// A voxel (resolution 0.02, half size 0.01) collides when its centre is in a part grown by 0.01
// and is the object when its centre is in `held` grown by 0.01 * sqrt(3) = 0.0173 (x from -0.0373
// to 0.0573). Grasps are placed so that the voxel centres used sit at known grasp-frame offsets
// (checked by expect_voxel_at()).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <opencv2/core.hpp>

#include "graspd/common/config.hpp"
#include "graspd/common/geometry.hpp"
#include "graspd/common/grasp.hpp"
#include "graspd/common/gripper.hpp"
#include "graspd/common/sight_lines.hpp"
#include "graspd/perception/collision_map.hpp"
#include "graspd/perception/config.hpp"
#include "graspd/planner/config.hpp"
#include "graspd/planner/grasp_checker.hpp"
#include "graspd/planner/planner_stage.hpp"
#include "graspd/planner/supports.hpp"

namespace graspd::planner {
namespace {

constexpr double kResolution = 0.02;
constexpr double kWidth = 0.04;

/// A grasp at `tcp` with closing axis x and approach z (y = z x x).
GraspProposal grasp_at(const Eigen::Vector3d& tcp, const Eigen::Vector3d& x, const Eigen::Vector3d& z,
                       double width = kWidth) {
  GraspProposal g;
  g.T_base_grasp.linear() = rotation_from_xz(x.normalized(), z.normalized());
  g.T_base_grasp.translation() = tcp;
  g.width = width;
  return g;
}

/// Top-down: close along base x, approach straight down (grasp y = base -y, z = base -z). The TCP
/// is 5 mm off a voxel centre in x so that voxel centres sit at x = -0.045, -0.025, ..., 0.035.
GraspProposal top_down() { return grasp_at({0.315, 0.01, 0.21}, {1, 0, 0}, {0, 0, -1}); }
/// Top-down mirrored in x offset: voxel centres at x = -0.035, ..., 0.025, 0.045.
GraspProposal top_down_shifted() { return grasp_at({0.305, 0.01, 0.21}, {1, 0, 0}, {0, 0, -1}); }
/// From the side: close along base y, approach along base +x (grasp y = base +z, up), TCP on a
/// voxel centre.
GraspProposal from_side() { return grasp_at({0.31, 0.01, 0.21}, {0, 1, 0}, {1, 0, 0}); }

/// Marks the voxel holding the grasp-frame point q occupied. Lazy evaluation (no pruning of eight
/// occupied siblings into one bigger leaf), as perception builds its maps: every voxel stays 2 cm.
void occupy(octomap::OcTree& map, const GraspProposal& g, const Eigen::Vector3d& q) {
  const Eigen::Vector3d p = g.T_base_grasp * q;
  map.updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())),
                 true, true);
  map.updateInnerOccupancy();
}

/// The test's geometry holds: the voxel holding q has its centre at q (in the grasp frame).
void expect_voxel_at(const octomap::OcTree& map, const GraspProposal& g, const Eigen::Vector3d& q) {
  const Eigen::Vector3d p = g.T_base_grasp * q;
  const octomap::point3d c = map.keyToCoord(map.coordToKey(p.x(), p.y(), p.z()));
  const Eigen::Vector3d centre = g.T_base_grasp.inverse() * Eigen::Vector3d(c.x(), c.y(), c.z());
  EXPECT_LT((centre - q).norm(), 1e-6)
      << "voxel centre " << centre.transpose() << " != " << q.transpose();
}

class GraspCheckerTest : public ::testing::Test {
 protected:
  GraspCheck check(const octomap::OcTree& map, const GraspProposal& g) const {
    return GraspChecker(gripper_, planner_).check(map, g);
  }
  GripperConfig gripper_;
  PlannerConfig planner_ = [] {
    PlannerConfig p;
    p.collision_margin = 0.005;  // the layout the tests below are drawn for
    return p;
  }();
  octomap::OcTree map_{kResolution};
};

TEST(GraspCheck, Names) {
  EXPECT_STREQ(to_string(GraspCheck::Clear), "clear");
  EXPECT_STREQ(to_string(GraspCheck::ApproachCollides), "approach collides");
  EXPECT_STREQ(to_string(GraspCheck::CloseCollides), "closing collides");
  EXPECT_STREQ(to_string(GraspCheck::LiftCollides), "lift collides");
}

TEST_F(GraspCheckerTest, EmptyMapIsClear) {
  EXPECT_EQ(check(map_, top_down()), GraspCheck::Clear);
  EXPECT_EQ(check(map_, from_side()), GraspCheck::Clear);
}

// An object filling the space between the fingers is what is grasped, not an obstacle, even where
// its surface voxels reach into the near finger's box.
TEST_F(GraspCheckerTest, ObjectBetweenFingersIsClear) {
  const GraspProposal g = top_down();
  for (double x : {-0.025, -0.005, 0.015})
    for (double y : {-0.02, 0.0, 0.02})
      for (double z : {-0.02, 0.0, 0.02}) occupy(map_, g, {x, y, z});
  expect_voxel_at(map_, g, {-0.025, 0.0, 0.0});
  ASSERT_EQ(map_.getNumLeafNodes(), 27u);

  // Without the object's region the contact-side voxels would be in the open near finger's sweep.
  const GripperGeometry open = GripperGeometry::approaching(gripper_);
  const Eigen::Vector3d contact_voxel(-0.025, 0.0, 0.0);
  ASSERT_TRUE(open.near_sweep(kWidth).contains(contact_voxel, 0.5 * kResolution));
  ASSERT_TRUE(open.held(kWidth).contains(contact_voxel, 0.5 * kResolution * std::sqrt(3.0)));

  EXPECT_EQ(check(map_, g), GraspCheck::Clear);
}

// A standing cylinder: a width proposed from the visible half underestimates the far
// side. The gripper approaches open, so the far side's voxels 4.5 cm from the TCP are the object
// (the old model put the far finger at the proposed width + margin: inside the object).
TEST_F(GraspCheckerTest, FarSideWiderThanProposedIsTheObject) {
  const GraspProposal g = top_down_shifted();
  for (double x : {-0.015, 0.005, 0.025, 0.045})
    for (double z : {-0.02, 0.0}) occupy(map_, g, {x, 0.0, z});
  expect_voxel_at(map_, g, {0.045, 0.0, 0.0});
  EXPECT_EQ(check(map_, g), GraspCheck::Clear);
}

// Occupied space in the open near finger at the grasp pose.
TEST_F(GraspCheckerTest, WallAtNearFingerCollides) {
  const GraspProposal g = from_side();
  for (double y : {-0.02, 0.0, 0.02})
    for (double z : {-0.02, 0.0, 0.02}) occupy(map_, g, {-0.04, y, z});
  expect_voxel_at(map_, g, {-0.04, 0.0, 0.0});
  EXPECT_EQ(check(map_, g), GraspCheck::GraspCollides);
}

// The same wall 4 cm further out (1.5 cm clear of finger + margin + half a voxel) is clear.
TEST_F(GraspCheckerTest, WallBesideNearFingerIsClear) {
  const GraspProposal g = from_side();
  for (double y : {-0.02, 0.0, 0.02})
    for (double z : {-0.02, 0.0, 0.02}) occupy(map_, g, {-0.08, y, z});
  expect_voxel_at(map_, g, {-0.08, 0.0, 0.0});
  EXPECT_EQ(check(map_, g), GraspCheck::Clear);
}

// Beyond the far pad (and the object's region) the open far finger hits it.
TEST_F(GraspCheckerTest, WallAtFarFingerCollides) {
  const GraspProposal g = from_side();
  for (double y : {-0.02, 0.0, 0.02})
    for (double z : {-0.02, 0.0, 0.02}) occupy(map_, g, {0.06, y, z});
  expect_voxel_at(map_, g, {0.06, 0.0, 0.0});
  EXPECT_EQ(check(map_, g), GraspCheck::GraspCollides);
}

// A thin grasp (1 cm): something 2.4 cm in front of the visible contact is between the open near
// finger and the contact, clear of the finger itself: the closing finger meets it first.
TEST_F(GraspCheckerTest, SomethingInFrontOfTheContactMakesClosingCollide) {
  GraspProposal g = from_side();
  g.width = 0.01;
  g.T_base_grasp.translation() += g.T_base_grasp.linear() * Eigen::Vector3d(0.004, 0, 0);
  occupy(map_, g, {-0.024, 0.0, 0.0});
  expect_voxel_at(map_, g, {-0.024, 0.0, 0.0});
  EXPECT_EQ(check(map_, g), GraspCheck::CloseCollides);
  // Control: at the contact it is the object.
  g.width = 0.03;
  EXPECT_EQ(check(map_, g), GraspCheck::Clear);
}

// Something right behind the fingers is in the palm.
TEST_F(GraspCheckerTest, ObstacleAtPalmCollides) {
  const GraspProposal g = from_side();
  occupy(map_, g, {0.0, 0.0, -0.06});
  expect_voxel_at(map_, g, {0.0, 0.0, -0.06});
  EXPECT_EQ(check(map_, g), GraspCheck::GraspCollides);
}

// 12 cm back along -z: behind the whole gripper at the grasp (the palm ends 8.5 cm back, voxel
// included), but in the corridor the gripper sweeps from the pre-grasp pose 10 cm back. The lift
// (base +z) moves sideways to it and never reaches it.
TEST_F(GraspCheckerTest, ObstacleInPregraspCorridorMakesApproachCollide) {
  const GraspProposal g = from_side();
  occupy(map_, g, {0.0, 0.0, -0.12});
  expect_voxel_at(map_, g, {0.0, 0.0, -0.12});
  EXPECT_EQ(check(map_, g), GraspCheck::ApproachCollides);

  // Control: with no approach sweep the same map is clear.
  gripper_.pregrasp_offset = 0.0;
  EXPECT_EQ(check(map_, g), GraspCheck::Clear);
}

// 6 cm above the TCP (base z) and 6 cm back (over the palm): clear of the open gripper at the grasp
// and along the approach (palm top + margin + half voxel = 5 cm), hit once the gripper has been
// lifted 2 cm.
TEST_F(GraspCheckerTest, ObstacleAbovePalmMakesLiftCollide) {
  const GraspProposal g = from_side();
  const Eigen::Vector3d above(0.0, 0.06, -0.06);  // grasp y = base up
  occupy(map_, g, above);
  expect_voxel_at(map_, g, above);
  EXPECT_TRUE((g.T_base_grasp * above - g.T_base_grasp.translation()).isApprox(Eigen::Vector3d(-0.06, 0, 0.06)));
  EXPECT_EQ(check(map_, g), GraspCheck::LiftCollides);

  // Control: a 1 cm lift stops short of it.
  gripper_.lift_height = 0.01;
  EXPECT_EQ(check(map_, g), GraspCheck::Clear);
}

// Approaching upward (grasp z = base +z) is rejected before any collision check.
TEST_F(GraspCheckerTest, UpwardApproachIsFromBelow) {
  EXPECT_EQ(check(map_, grasp_at({0.31, 0.01, 0.21}, {1, 0, 0}, {0, 0, 1})), GraspCheck::FromBelow);
}

// The limit is planner.max_upward_approach_deg (10 deg) above horizontal.
TEST_F(GraspCheckerTest, UpwardApproachLimitIsConfigured) {
  const auto tilted = [](double deg) {
    const double a = deg * M_PI / 180.0;
    return grasp_at({0.31, 0.01, 0.21}, {0, 1, 0}, {std::cos(a), 0, std::sin(a)});
  };
  EXPECT_EQ(check(map_, tilted(5)), GraspCheck::Clear);
  EXPECT_EQ(check(map_, tilted(15)), GraspCheck::FromBelow);
  EXPECT_EQ(check(map_, tilted(-60)), GraspCheck::Clear);  // downward is fine
  planner_.max_upward_approach_deg = 20;
  EXPECT_EQ(check(map_, tilted(15)), GraspCheck::Clear);
}

// A top-down grasp low over a table, its fingertips (1 cm past the TCP) at the top of the table's
// voxels: in a 1 cm map with the default 2 mm margin those voxels, their centres 1.5 cm below
// the TCP, are in the fingers. The planner takes it planner.back_off (5 mm) back along its approach,
// where it is clear, with its contact and width as proposed; without the back-off it is rejected.
TEST(PlannerBackOff, AGraspWhoseFingertipsTouchTheTableIsTakenBackAlongItsApproach) {
  octomap::OcTree map(0.01);
  for (double x = 0.205; x < 0.42; x += 0.01)
    for (double y = -0.095; y < 0.1; y += 0.01) map.updateNode(octomap::point3d(x, y, 0.195f), true, true);
  map.updateInnerOccupancy();
  GraspProposal g = grasp_at({0.31, 0.0, 0.21}, {1, 0, 0}, {0, 0, -1});
  g.contact_base = {0.29, 0.0, 0.21};
  ASSERT_EQ(GraspChecker(GripperConfig{}, PlannerConfig{}).check(map, g), GraspCheck::GraspCollides);

  PlannerConfig none;
  none.back_off = 0;
  const Plan rejected = PlannerStage(GripperConfig{}, none).plan(map, {g});
  EXPECT_EQ(rejected.clear, 0u);
  EXPECT_EQ(rejected.backed_off, 0u);
  EXPECT_EQ(rejected.rejected.at(GraspCheck::GraspCollides), 1);

  const PlannerConfig defaults;
  ASSERT_DOUBLE_EQ(defaults.back_off, 0.005);
  const Plan plan = PlannerStage(GripperConfig{}, defaults).plan(map, {g});
  ASSERT_EQ(plan.clear, 1u);
  EXPECT_EQ(plan.backed_off, 1u);
  const GraspProposal& taken = plan.grasps.front();
  EXPECT_TRUE(taken.collision_free);
  EXPECT_TRUE(taken.T_base_grasp.translation().isApprox(Eigen::Vector3d(0.31, 0.0, 0.215), 1e-9));
  EXPECT_TRUE(taken.T_base_grasp.linear().isApprox(g.T_base_grasp.linear()));
  EXPECT_TRUE(taken.contact_base.isApprox(g.contact_base));
  EXPECT_DOUBLE_EQ(taken.width, g.width);

  // Nearer the table than the back-off can mend (fingertips 1 mm above it), it is still rejected.
  g.T_base_grasp.translation().z() = 0.206;
  EXPECT_EQ(PlannerStage(GripperConfig{}, defaults).plan(map, {g}).clear, 0u);
}

// read_collision_map: writeBinaryData bytes come back as the same map; bad input gives null.
TEST(ReadCollisionMap, RoundTrip) {
  octomap::OcTree tree(kResolution);
  tree.updateNode(octomap::point3d(0.11f, 0.21f, 0.31f), true);
  tree.updateNode(octomap::point3d(-0.5f, 0.3f, 0.05f), true);
  std::ostringstream out(std::ios::binary);
  tree.writeBinaryData(out);
  const std::string bytes = out.str();

  const auto back = read_collision_map(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), kResolution);
  ASSERT_NE(back, nullptr);
  EXPECT_DOUBLE_EQ(back->getResolution(), kResolution);
  EXPECT_EQ(back->getNumLeafNodes(), tree.getNumLeafNodes());
  const octomap::OcTreeNode* node = back->search(0.11, 0.21, 0.31);
  ASSERT_NE(node, nullptr);
  EXPECT_TRUE(back->isNodeOccupied(node));
}

TEST(ReadCollisionMap, EmptyBytesGiveEmptyMap) {
  const uint8_t none = 0;
  const auto empty = read_collision_map(&none, 0, kResolution);
  ASSERT_NE(empty, nullptr);
  EXPECT_EQ(empty->getNumLeafNodes(), 0u);
}

TEST(ReadCollisionMap, BadResolutionOrTruncatedBytesGiveNull) {
  const uint8_t byte = 0xff;
  EXPECT_EQ(read_collision_map(&byte, 1, 0.0), nullptr);
  EXPECT_EQ(read_collision_map(&byte, 1, -0.02), nullptr);
  EXPECT_EQ(read_collision_map(&byte, 1, kResolution), nullptr);  // half a node header
}

// ---- unseen space: a box 5 cm thick and tall on a table, seen once from low on its -x side ----

/// The depth a camera at T_base_camera measures of the box [lo, hi] standing on the table z = 0
/// (metres along the optical axis; no reading where a ray meets neither).
std::vector<float> render_box_on_table(const PinholeCamera& cam, const Eigen::Isometry3d& T_base_camera,
                                       const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::vector<float> depth(static_cast<size_t>(cam.width * cam.height), 0.0f);
  const Eigen::Vector3d o = T_base_camera.translation();
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray_c = cam.deproject(u + 0.5, v + 0.5, 1.0);  // z = 1 along the optical axis
      const Eigen::Vector3d d = T_base_camera.linear() * ray_c;
      double t = std::numeric_limits<double>::infinity();
      // The box (slabs), then the table.
      double t0 = 0, t1 = t;
      bool hit = true;
      for (int i = 0; i < 3 && hit; ++i) {
        const double a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
        t0 = std::max(t0, std::min(a, b));
        t1 = std::min(t1, std::max(a, b));
        hit = t0 <= t1;
      }
      if (hit) t = t0;
      if (d.z() < 0) t = std::min(t, -o.z() / d.z());
      if (std::isfinite(t)) depth[static_cast<size_t>(v * cam.width + u)] = static_cast<float>(t);  // z of ray_c is 1
    }
  return depth;
}

/// The box [-0.025, 0.025] x [-half_y, half_y] x [0, 0.05].
std::vector<float> render_box_on_table(const PinholeCamera& cam, const Eigen::Isometry3d& T_base_camera,
                                       double half_y) {
  return render_box_on_table(cam, T_base_camera, {-0.025, -half_y, 0.0}, {0.025, half_y, 0.05});
}

/// A 640 x 480 depth camera at `eye` looking at `target`.
std::pair<PinholeCamera, Eigen::Isometry3d> camera_looking_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  PinholeCamera cam;
  cam.width = 640;
  cam.height = 480;
  cam.fx = cam.fy = 520;
  cam.cx = 320;
  cam.cy = 240;
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << x, z.cross(x), z;
  T.translation() = eye;
  return {cam, T};
}

// A box lying flat, 2.5 cm thick, taken from above across its 6 cm width, the fingertips 9 mm
// above the table: in the map perception builds of it, the table's top voxels are solid up to
// their top. At the default resolution the grasp is clear; in a 1 cm map those voxels reach into
// the fingertips, as the tabletop protocol's lying objects met them (docs/benchmarks.md).
TEST(GraspCheckerResolution, ALowGraspOnALyingBoxIsClearAtTheDefaultResolution) {
  const auto [cam, T_base_camera] = camera_looking_at({-0.35, 0.0, 0.5}, {0.0, 0.0, 0.0125});
  const std::vector<float> depth =
      render_box_on_table(cam, T_base_camera, {-0.03, -0.06, 0.0}, {0.03, 0.06, 0.025});
  cv::Mat1f image(cam.height, cam.width, const_cast<float*>(depth.data()));
  image.setTo(std::numeric_limits<float>::quiet_NaN(), image == 0.0f);
  const GripperConfig gripper;
  const GraspChecker checker(gripper, PlannerConfig{});
  GraspProposal g = grasp_at({0.0, 0.0, 0.009 + gripper.fingertip_offset}, {1, 0, 0}, {0, 0, -1}, 0.06);
  g.contact_base = {-0.03, 0.0, g.T_base_grasp.translation().z()};
  const double resolution = PerceptionConfig{}.octomap_resolution;
  ASSERT_LE(resolution, 0.005);
  const auto fine = perception::build_collision_map(image, cam, T_base_camera, resolution, 2);
  EXPECT_EQ(checker.check(*fine, g), GraspCheck::Clear);
  const auto coarse = perception::build_collision_map(image, cam, T_base_camera, 0.01, 2);
  EXPECT_EQ(checker.check(*coarse, g), GraspCheck::GraspCollides);
  // Nearer the table than half the finer voxel and the margin, it collides in both.
  g.T_base_grasp.translation().z() = 0.004 + gripper.fingertip_offset;
  EXPECT_EQ(checker.check(*fine, g), GraspCheck::GraspCollides);
}

// A lying box taken from above across x, 6 cm as proposed, its near face at the visible contact,
// seen from its near side. A box 7.75 cm long reaches 7.5 mm past the far pad of the open gripper:
// the far finger lands on its top. Its top's last voxel is within planner.object_tolerance of the
// region between the fingers but not within half its own diagonal: it is the far finger's
// obstacle, not the object. A box 7 cm long ends inside the opening: clear.
TEST(GraspCheckerResolution, WhatLiesUnderTheFarFingerIsAnObstacleThoughNearTheObject) {
  const auto [cam, T_base_camera] = camera_looking_at({-0.35, 0.0, 0.5}, {0.0, 0.0, 0.0125});
  const GripperConfig gripper;
  const GraspChecker checker(gripper, PlannerConfig{});
  const double resolution = PerceptionConfig{}.octomap_resolution;
  ASSERT_LT(std::sqrt(3.0) * 0.5 * resolution, PlannerConfig{}.object_tolerance);
  const GraspProposal g = grasp_at({0.0, 0.0, 0.015 + gripper.fingertip_offset}, {1, 0, 0}, {0, 0, -1}, 0.06);
  const auto check_box_ending_at = [&](double far_x) {
    const std::vector<float> depth = render_box_on_table(cam, T_base_camera, {-0.03, -0.03, 0.0}, {far_x, 0.03, 0.025});
    cv::Mat1f image(cam.height, cam.width, const_cast<float*>(depth.data()));
    image.setTo(std::numeric_limits<float>::quiet_NaN(), image == 0.0f);
    return checker.check(*perception::build_collision_map(image, cam, T_base_camera, resolution, 2), g);
  };
  EXPECT_EQ(check_box_ending_at(0.0475), GraspCheck::GraspCollides);
  EXPECT_EQ(check_box_ending_at(0.04), GraspCheck::Clear);
}

struct BoxSeenFromItsSide {
  PinholeCamera cam;
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
  octomap::OcTree map{0.01};
  SightLines sight;

  /// half_y: half the box's length along y
  explicit BoxSeenFromItsSide(double half_y) {
    // 0.9 m away on the -x side, 26.6 deg above the table, looking at the box's middle; its sight
    // lines in blocks of 2 pixels, as perception makes them.
    std::tie(cam, T_base_camera) = camera_looking_at({-0.8, 0.0, 0.425}, {0.0, 0.0, 0.025});
    const std::vector<float> depth = render_box_on_table(cam, T_base_camera, half_y);
    sight = SightLines(depth.data(), cam, T_base_camera, 2);
    for (double px = -0.025; px <= 0.025 + 1e-9; px += 0.01)
      for (double py = -half_y; py <= half_y + 1e-9; py += 0.01)
        for (double pz = 0.005; pz <= 0.045 + 1e-9; pz += 0.01) map.updateNode(px, py, pz, true);
    for (double px = -0.3; px <= 0.3; px += 0.01)
      for (double py = -0.3; py <= 0.3; py += 0.01) map.updateNode(px, py, -0.005, true);
  }
};

// A box 20 cm long, taken from above across its thickness with the near finger on the camera's
// side: the palm and the near finger move through space the camera saw; the far finger closes on
// the box's unseen side, where it may. With its "visible contact" in the air in the box's shadow
// (as a mixed pixel at an edge gives one), a grasp has its near finger in space no frame saw:
// refused, though nothing occupied is in its way.
TEST(GraspCheckerUnseen, TheNearFingerAndThePalmMustBeInSeenSpaceTheFarFingerNeedNot) {
  const BoxSeenFromItsSide scene(0.1);
  const GripperConfig gripper;
  PlannerConfig planner;
  planner.unseen_space = "contact";  // the near finger at the grasp: its visible contact was seen
  const GraspChecker checker(gripper, planner);
  const SeenSpace seen{&scene.sight, nullptr};
  ASSERT_TRUE(seen.seen({-0.06, 0.0, 0.03})) << "in front of the box, on the camera's side";
  ASSERT_FALSE(seen.seen({0.06, 0.0, 0.02})) << "in the box's shadow";

  const GraspProposal from_above = grasp_at({0.0, 0.0, 0.035}, {1, 0, 0}, {0, 0, -1}, 0.05);
  EXPECT_EQ(checker.check(scene.map, from_above), GraspCheck::Clear);
  EXPECT_EQ(checker.check(scene.map, from_above, &seen), GraspCheck::Clear);

  const GraspProposal in_the_shadow = grasp_at({0.055, 0.0, 0.02}, {0, 1, 0}, {0, 0, -1}, 0.03);
  EXPECT_EQ(checker.check(scene.map, in_the_shadow), GraspCheck::Clear) << "nothing occupied is in its way";
  EXPECT_EQ(checker.check(scene.map, in_the_shadow, &seen), GraspCheck::ApproachUnseen);
  planner.unseen_space = "avoid";  // the whole approach: the same two answers
  EXPECT_EQ(GraspChecker(gripper, planner).check(scene.map, from_above, &seen), GraspCheck::Clear);
  EXPECT_EQ(GraspChecker(gripper, planner).check(scene.map, in_the_shadow, &seen), GraspCheck::ApproachUnseen);
  planner.unseen_space = "free";
  EXPECT_EQ(GraspChecker(gripper, planner).check(scene.map, in_the_shadow, &seen), GraspCheck::Clear);
}

// The same rule along the approach: a 5 cm box taken from its unseen +x side, approaching towards
// the camera through the box's shadow, is refused; from the camera's side it is taken.
TEST(GraspCheckerUnseen, AnApproachThroughTheShadowIsRefusedAndOneThroughSeenSpaceIsNot) {
  const BoxSeenFromItsSide scene(0.025);
  PlannerConfig planner;
  planner.unseen_space = "avoid";
  const GraspChecker checker(GripperConfig{}, planner);
  const SeenSpace seen{&scene.sight, nullptr};
  const GraspProposal from_behind = grasp_at({0.0, 0.0, 0.03}, {0, 1, 0}, {-1, 0, 0}, 0.05);
  EXPECT_EQ(checker.check(scene.map, from_behind), GraspCheck::Clear);
  EXPECT_EQ(checker.check(scene.map, from_behind, &seen), GraspCheck::ApproachUnseen);
  planner.unseen_space = "contact";  // its near finger at the grasp stands beside the box, seen
  EXPECT_EQ(GraspChecker(GripperConfig{}, planner).check(scene.map, from_behind, &seen), GraspCheck::Clear);
  const GraspProposal from_the_front = grasp_at({0.0, 0.0, 0.03}, {0, 1, 0}, {1, 0, 0}, 0.05);
  EXPECT_EQ(checker.check(scene.map, from_the_front, &seen), GraspCheck::Clear);
}

// ---- supports: the table's body under its seen face (planner.support) ----

/// The 5 cm box 20 cm long on its table as perception sees it from low on its -x side: its 5 mm
/// map (the box's shadow on the table holds nothing) and its sight lines.
struct BoxAndTableAsPerceptionSeesThem {
  PinholeCamera cam;
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
  std::unique_ptr<octomap::OcTree> map;
  SightLines sight;

  BoxAndTableAsPerceptionSeesThem() {
    std::tie(cam, T_base_camera) = camera_looking_at({-0.8, 0.0, 0.425}, {0.0, 0.0, 0.025});
    std::vector<float> depth = render_box_on_table(cam, T_base_camera, 0.1);
    const PerceptionConfig perception;
    for (float& z : depth)
      if (z > perception.max_depth) z = 0;  // as perception clips the frame
    sight = SightLines(depth.data(), cam, T_base_camera, 2);
    cv::Mat1f image(cam.height, cam.width, depth.data());
    image.setTo(std::numeric_limits<float>::quiet_NaN(), image == 0.0f);
    map = perception::build_collision_map(image, cam, T_base_camera, perception.octomap_resolution, 2);
  }
};

// The table is the one support (the box's 5 x 20 cm top is smaller than planner.support.min_area):
// its face at z = 0; under it, to the thickness, solid where the camera did not see (behind the
// seen face, and in the box's shadow, where the map has nothing); above it or deeper, not.
TEST(Supports, ATableSeenFromAboveIsSolidUnderItsFaceWhereverItWasNotSeen) {
  const BoxAndTableAsPerceptionSeesThem scene;
  const SupportConfig config;
  const Supports supports(*scene.map, scene.sight, config);
  ASSERT_EQ(supports.planes().size(), 1u);
  // Its face where the checks see its voxels': solid up to their top, at most a voxel above it.
  const double resolution = PerceptionConfig{}.octomap_resolution;
  EXPECT_GE(supports.planes().front().top, 0.0);
  EXPECT_LE(supports.planes().front().top, resolution + 0.001);
  const Eigen::Vector3d in_the_shadow(0.06, 0.0, -0.005);
  ASSERT_EQ(scene.map->search(in_the_shadow.x(), in_the_shadow.y(), 0.0), nullptr) << "the map holds nothing there";
  EXPECT_TRUE(supports.solid(in_the_shadow));
  EXPECT_TRUE(supports.solid({-0.1, 0.0, -0.005})) << "under the face the camera saw";
  EXPECT_FALSE(supports.solid({0.06, 0.0, resolution + 0.002})) << "above the face";
  EXPECT_FALSE(supports.solid({0.06, 0.0, -config.thickness - 0.005})) << "below the thickness";
  EXPECT_FALSE(supports.solid({5.0, 0.0, -0.005})) << "beyond what was seen of it";
  // Without sight lines nothing tells what was seen: no supports.
  EXPECT_TRUE(Supports(*scene.map, SightLines(), config).planes().empty());
}

// The box taken from above across its thickness, tilted 12 deg about y so that the far finger, in
// the box's shadow, reaches 1.4 cm below the table's top voxels while the near one stays above
// them: the map has nothing there, so only the support's body refuses it. 2 cm higher it is clear.
TEST(Supports, AFingerInTheTableBehindTheObjectIsRefused) {
  const BoxAndTableAsPerceptionSeesThem scene;
  const Supports supports(*scene.map, scene.sight, SupportConfig{});
  const SeenSpace seen{&scene.sight, nullptr, &supports};
  const SeenSpace without{&scene.sight, nullptr, nullptr};
  const double a = 12 * M_PI / 180;
  const Eigen::Vector3d x(std::cos(a), 0, -std::sin(a)), z(-std::sin(a), 0, -std::cos(a));
  const GraspChecker checker(GripperConfig{}, PlannerConfig{});
  GraspProposal low = grasp_at({0.0, 0.0, 0.013}, x, z, 0.05);
  EXPECT_EQ(checker.check(*scene.map, low, &without, "free"), GraspCheck::Clear);
  EXPECT_EQ(checker.check(*scene.map, low, &seen, "free"), GraspCheck::SupportCollides);
  GraspProposal higher = grasp_at({0.0, 0.0, 0.033}, x, z, 0.05);
  EXPECT_EQ(checker.check(*scene.map, higher, &seen, "free"), GraspCheck::Clear);
}

// ---- the free gripper's turns about the closing axis (planner.turn_step_deg) ----

/// Whether two grasps close along the same axis through the same TCP (turned about it, or not).
void expect_turned_about_its_closing_axis(const GraspProposal& taken, const GraspProposal& proposed) {
  EXPECT_TRUE(taken.T_base_grasp.translation().isApprox(proposed.T_base_grasp.translation(), 1e-9));
  EXPECT_TRUE(taken.T_base_grasp.linear().col(0).isApprox(proposed.T_base_grasp.linear().col(0), 1e-9));
  EXPECT_FALSE(taken.T_base_grasp.linear().col(2).isApprox(proposed.T_base_grasp.linear().col(2), 1e-3));
  EXPECT_DOUBLE_EQ(taken.width, proposed.width);
}

// A 5 cm box taken across y from the camera's side, horizontally: a post 12 cm in front of it
// stands in the approach. Without turns the grasp is rejected; with them it is taken turned about
// its closing axis, its approach tilted down over the post, through space the camera saw.
TEST(PlannerTurns, AGraspWhoseApproachCollidesIsTakenAtItsNearestClearTurn) {
  BoxSeenFromItsSide scene(0.025);
  for (double pz = 0.005; pz <= 0.085; pz += 0.01) scene.map.updateNode(-0.125, 0.0, pz, true);
  const SeenSpace seen{&scene.sight, nullptr};
  const GraspProposal from_the_front = grasp_at({0.0, 0.0, 0.03}, {0, 1, 0}, {1, 0, 0}, 0.05);
  PlannerConfig planner;
  planner.turn_step_deg = 0;
  ASSERT_EQ(GraspChecker(GripperConfig{}, planner).check(scene.map, from_the_front, &seen),
            GraspCheck::ApproachCollides);
  const Plan rejected = PlannerStage(GripperConfig{}, planner).plan(scene.map, {from_the_front}, nullptr, &seen);
  EXPECT_EQ(rejected.clear, 0u);
  EXPECT_EQ(rejected.turned, 0u);

  planner.turn_step_deg = 15;
  const Plan plan = PlannerStage(GripperConfig{}, planner).plan(scene.map, {from_the_front}, nullptr, &seen);
  ASSERT_EQ(plan.clear, 1u);
  EXPECT_EQ(plan.turned, 1u);
  const GraspProposal& taken = plan.grasps.front();
  EXPECT_TRUE(taken.collision_free);
  expect_turned_about_its_closing_axis(taken, from_the_front);
  const Eigen::Vector3d approach = taken.T_base_grasp.linear().col(2);
  EXPECT_GT(approach.x(), 0.0) << "still from the camera's side";
  EXPECT_LT(approach.z(), 0.0) << "down over the post";
  EXPECT_EQ(GraspChecker(GripperConfig{}, planner).check(scene.map, taken, &seen, "avoid"), GraspCheck::Clear);
  // The nearest clear turn: 15 deg less either way collides.
  const double angle = std::acos(std::clamp(approach.dot(Eigen::Vector3d::UnitX()), -1.0, 1.0));
  const double sign = approach.z() < 0 ? 1 : -1;
  for (const double t : {angle - M_PI / 12, -angle + M_PI / 12}) {
    const GraspProposal nearer = turned(from_the_front, sign * t);
    EXPECT_NE(GraspChecker(GripperConfig{}, planner).check(scene.map, nearer, &seen, "free"), GraspCheck::Clear)
        << t * 180 / M_PI << " deg";
  }

  // Behind a grasp clear as proposed, with planner.turn_until_clear 1, it is not turned: the best
  // grasp is known.
  const GraspProposal from_above = grasp_at({0.0, 0.0, 0.035}, {1, 0, 0}, {0, 0, -1}, 0.05);
  ASSERT_EQ(GraspChecker(GripperConfig{}, planner).check(scene.map, from_above, &seen), GraspCheck::Clear);
  planner.turn_until_clear = 1;
  const Plan one = PlannerStage(GripperConfig{}, planner).plan(scene.map, {from_above, from_the_front}, nullptr, &seen);
  EXPECT_EQ(one.clear, 1u);
  EXPECT_EQ(one.turned, 0u);
  planner.turn_until_clear = 2;
  const Plan two = PlannerStage(GripperConfig{}, planner).plan(scene.map, {from_above, from_the_front}, nullptr, &seen);
  EXPECT_EQ(two.clear, 2u);
  EXPECT_EQ(two.turned, 1u);

  planner.max_turn_deg = 15;  // not far enough
  EXPECT_EQ(PlannerStage(GripperConfig{}, planner).plan(scene.map, {from_the_front}, nullptr, &seen).clear, 0u);
}

// A grasp from the box's unseen side, refused for approaching through its shadow
// (planner.unseen_space "avoid"), is taken turned until its approach comes through seen space.
TEST(PlannerTurns, AGraspThroughTheShadowIsTakenTurnedIntoSeenSpace) {
  const BoxSeenFromItsSide scene(0.025);
  const SeenSpace seen{&scene.sight, nullptr};
  const GraspProposal from_behind = grasp_at({0.0, 0.0, 0.03}, {0, 1, 0}, {-1, 0, 0}, 0.05);
  PlannerConfig planner;
  planner.unseen_space = "avoid";
  planner.turn_step_deg = 15;
  planner.max_turn_deg = 180;
  ASSERT_EQ(GraspChecker(GripperConfig{}, planner).check(scene.map, from_behind, &seen), GraspCheck::ApproachUnseen);
  const Plan plan = PlannerStage(GripperConfig{}, planner).plan(scene.map, {from_behind}, nullptr, &seen);
  ASSERT_EQ(plan.clear, 1u);
  EXPECT_EQ(plan.turned, 1u);
  expect_turned_about_its_closing_axis(plan.grasps.front(), from_behind);
  EXPECT_LT(plan.grasps.front().T_base_grasp.linear().col(2).z(), 0.0) << "from above";

  // A turned grasp respects unseen space as planner.turn_unseen_space says: with "free" the first
  // turn is taken, its approach still through the shadow.
  const auto turn_of = [&](const GraspProposal& g) {
    return std::acos(std::clamp(g.T_base_grasp.linear().col(2).dot(from_behind.T_base_grasp.linear().col(2)), -1.0, 1.0));
  };
  planner.turn_unseen_space = "free";
  const Plan free = PlannerStage(GripperConfig{}, planner).plan(scene.map, {from_behind}, nullptr, &seen);
  ASSERT_EQ(free.clear, 1u);
  EXPECT_NEAR(turn_of(free.grasps.front()), M_PI / 12, 1e-9);
  EXPECT_EQ(GraspChecker(GripperConfig{}, planner).check(scene.map, free.grasps.front(), &seen),
            GraspCheck::ApproachUnseen);
  EXPECT_GT(turn_of(plan.grasps.front()), M_PI / 12 + 1e-9);
}

// planner.unseen_space "prefer": the grasps that approach through seen space come first; one
// clear only with unseen space free is the last resort, not refused.
TEST(PlannerTurns, PreferringSeenSpaceRanksAnApproachThroughTheShadowLast) {
  const BoxSeenFromItsSide scene(0.025);
  const SeenSpace seen{&scene.sight, nullptr};
  const GraspProposal from_behind = grasp_at({0.0, 0.0, 0.03}, {0, 1, 0}, {-1, 0, 0}, 0.05);
  const GraspProposal from_the_front = grasp_at({0.0, 0.0, 0.03}, {0, 1, 0}, {1, 0, 0}, 0.05);
  PlannerConfig planner;
  ASSERT_EQ(planner.unseen_space, "prefer") << "the default";
  planner.turn_step_deg = 0;  // turned, it would approach through seen space
  ASSERT_EQ(GraspChecker(GripperConfig{}, planner).check(scene.map, from_behind, &seen), GraspCheck::ApproachUnseen);
  const Plan plan =
      PlannerStage(GripperConfig{}, planner).plan(scene.map, {from_behind, from_the_front}, nullptr, &seen);
  ASSERT_EQ(plan.clear, 2u);
  EXPECT_EQ(plan.through_unseen, 1u);
  EXPECT_TRUE(plan.grasps[0].T_base_grasp.isApprox(from_the_front.T_base_grasp));
  EXPECT_TRUE(plan.grasps[1].T_base_grasp.isApprox(from_behind.T_base_grasp));

  planner.unseen_space = "avoid";
  const Plan avoided =
      PlannerStage(GripperConfig{}, planner).plan(scene.map, {from_behind, from_the_front}, nullptr, &seen);
  ASSERT_EQ(avoided.clear, 1u);
  EXPECT_EQ(avoided.rejected.at(GraspCheck::ApproachUnseen), 1);
}

TEST(PlannerTurns, TurnAnglesAreNearestFirstAndTurnOnceAtHalfACircle) {
  EXPECT_EQ(turn_angles(0, 90), std::vector<double>{0});
  const std::vector<double> t = turn_angles(45, 180);
  ASSERT_EQ(t.size(), 8u);  // 0, +-45, +-90, +-135, 180
  EXPECT_DOUBLE_EQ(t[1], M_PI / 4);
  EXPECT_DOUBLE_EQ(t[2], -M_PI / 4);
  EXPECT_DOUBLE_EQ(t[7], M_PI);
}

}  // namespace
}  // namespace graspd::planner
