// The simulated depth camera, its noise model, the procedural meshes and furniture (scenes and
// their cameras: test_scenes.cpp).
#include <cmath>

#include <stdexcept>

#include <gtest/gtest.h>

#include "graspd/sim/depth_camera.hpp"
#include "graspd/sim/depth_noise.hpp"
#include "graspd/sim/episode.hpp"
#include "graspd/sim/furniture.hpp"
#include "graspd/sim/mesh.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::sim {
namespace {

TEST(Mesh, ProceduralShapesAreClosedWithTheirAnalyticVolume) {
  EXPECT_NEAR(make_box({0.05f, 0.07f, 0.10f}).volume(), 0.05 * 0.07 * 0.10, 1e-9);
  EXPECT_NEAR(make_cylinder(0.03f, 0.1f, 64).volume(), M_PI * 0.03 * 0.03 * 0.1, 0.01 * M_PI * 0.03 * 0.03 * 0.1);
  const double sphere = 4.0 / 3.0 * M_PI * 0.04 * 0.04 * 0.04;
  EXPECT_NEAR(make_ellipsoid({0.04f, 0.04f, 0.04f}, 48, 64).volume(), sphere, 0.01 * sphere);
  const double capsule = sphere * (0.03 * 0.03 * 0.03) / (0.04 * 0.04 * 0.04) + M_PI * 0.03 * 0.03 * 0.05;
  EXPECT_NEAR(make_capsule(0.03f, 0.05f, 24, 64).volume(), capsule, 0.02 * capsule);
  const auto b = make_superquadric({0.02f, 0.03f, 0.04f}, 0.3f, 0.3f).bounds();
  EXPECT_NEAR(b.max().z(), 0.04f, 1e-5);
  EXPECT_NEAR(b.max().y(), 0.03f, 1e-3);
}

PinholeCamera small_camera() {
  PinholeCamera c;
  c.width = 160;
  c.height = 120;
  c.fx = c.fy = 150;
  c.cx = 80;
  c.cy = 60;
  return c;
}

TEST(DepthCamera, PlaneAndBoxMatchAnalyticDepthToAMillimetre) {
  RayCastScene scene;
  // A wall at z = 1.0 in front of the camera and a 0.2 m cube whose front face is at z = 0.7.
  Eigen::Isometry3f wall = Eigen::Isometry3f::Identity();
  wall.translation() = Eigen::Vector3f(0, 0, 1.05f);
  scene.add(make_box({4, 4, 0.1f}), wall, 1);
  Eigen::Isometry3f cube = Eigen::Isometry3f::Identity();
  cube.translation() = Eigen::Vector3f(0, 0, 0.8f);
  scene.add(make_box({0.2f, 0.2f, 0.2f}), cube, 2);
  scene.commit();
  const auto cam = small_camera();
  const auto image = scene.render(cam, Eigen::Isometry3d::Identity());
  int checked = 0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const bool on_cube = std::abs(ray.x() * 0.7) < 0.1 && std::abs(ray.y() * 0.7) < 0.1;
      const double expected = on_cube ? 0.7 : 1.0;
      // Skip the cube's silhouette, where the side faces are hit at grazing angles.
      if (std::abs(std::abs(ray.x() * 0.7) - 0.1) < 0.01 || std::abs(std::abs(ray.y() * 0.7) - 0.1) < 0.01) continue;
      ASSERT_NEAR(image.depth(v, u), expected, 1e-3) << u << "," << v;
      EXPECT_EQ(image.mask(v, u), on_cube ? 2 : 1);
      ++checked;
    }
  EXPECT_GT(checked, 15000);
}

TEST(DepthCamera, TiltedPlaneMatchesAnalyticDepth) {
  RayCastScene scene;
  Eigen::Isometry3f plane = Eigen::Isometry3f::Identity();
  plane.linear() = Eigen::AngleAxisf(0.6f, Eigen::Vector3f::UnitY()).toRotationMatrix();
  plane.translation() = Eigen::Vector3f(0, 0, 0.8f);
  scene.add(make_box({3, 3, 0.001f}), plane, 1);
  scene.commit();
  const auto cam = small_camera();
  const auto image = scene.render(cam, Eigen::Isometry3d::Identity());
  const Eigen::Vector3d n = plane.linear().col(2).cast<double>();
  const Eigen::Vector3d p0 = plane.translation().cast<double>() - 0.0005 * n;  // the face towards the camera
  for (int v = 0; v < cam.height; v += 7)
    for (int u = 0; u < cam.width; u += 7) {
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const double t = p0.dot(n) / ray.dot(n);
      ASSERT_NEAR(image.depth(v, u), t, 1e-3);
    }
}

TEST(DepthNoise, DeterministicPerSeedAndRemovesSilhouettes) {
  const TabletopScene s = make_tabletop_scene(3, 7);
  const auto cam = thesis_camera();
  const auto T = camera_on_sphere(s.workspace_centre, 0.6, 60 * M_PI / 180, 1.0);
  const auto exact = s.ray_cast_scene().render(cam, T);
  const DepthNoiseConfig config;
  const cv::Mat1f a = add_depth_noise(exact.depth, cam.fx, config, 11);
  const cv::Mat1f b = add_depth_noise(exact.depth, cam.fx, config, 11);
  const cv::Mat1f c = add_depth_noise(exact.depth, cam.fx, config, 12);
  cv::Mat diff_ab = (a != b) & (a == a);  // NaN != NaN: compare only readings
  EXPECT_EQ(cv::countNonZero(diff_ab), 0);
  cv::Mat diff_ac = (a != c) & (a == a) & (c == c);
  EXPECT_GT(cv::countNonZero(diff_ac), 1000);

  int interior = 0, interior_kept = 0, edge = 0, edge_kept = 0;
  double max_error = 0;
  for (int v = 5; v < cam.height - 5; ++v)
    for (int u = 5; u < cam.width - 5; ++u) {
      if (std::isnan(exact.depth(v, u))) continue;
      const float z = exact.depth(v, u);
      const bool at_edge = std::abs(exact.depth(v, u + 2) - z) > 0.03f || std::abs(exact.depth(v + 2, u) - z) > 0.03f ||
                           std::abs(exact.depth(v, u - 2) - z) > 0.03f || std::abs(exact.depth(v - 2, u) - z) > 0.03f;
      const bool kept = !std::isnan(a(v, u));
      if (at_edge) {
        ++edge;
        edge_kept += kept;
      } else {
        ++interior;
        interior_kept += kept;
        if (kept) max_error = std::max(max_error, static_cast<double>(std::abs(a(v, u) - z)));
      }
    }
  ASSERT_GT(edge, 100);
  EXPECT_LT(static_cast<double>(edge_kept) / edge, 0.5) << "silhouettes keep their depth";
  EXPECT_GT(static_cast<double>(interior_kept) / interior, 0.8) << "smooth surfaces lose their depth";
  EXPECT_LT(max_error, 0.05);
}

TEST(Furniture, SupportsAreTheTopsOfBoardsWithinTheFootprint) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 40; ++i) {
    const Furniture f = make_random_furniture(rng);
    ASSERT_FALSE(f.supports.empty()) << f.kind;
    EXPECT_FALSE(f.parts.empty());
    double top = 0;
    for (const auto& part : f.parts) top = std::max(top, static_cast<double>(part.bounds().max().z()));
    EXPECT_LE(top, 2.0 + 1e-6) << f.kind;
    for (const auto& s : f.supports) {
      EXPECT_TRUE(f.footprint.contains(s.centre.head<2>())) << f.kind;
      EXPECT_GT(s.area(), 0.0);
      // Something solid lies just below the support's centre: a ray down hits at the surface.
      RayCastScene rc;
      for (const auto& part : f.parts) rc.add(part, Eigen::Isometry3f::Identity(), 1);
      rc.commit();
      const double t = rc.cast(s.centre + Eigen::Vector3d(0, 0, 0.001), -Eigen::Vector3d::UnitZ());
      EXPECT_NEAR(t, 0.001, 1e-4) << f.kind;
    }
    if (f.kind == "table" || f.kind == "round_table") {
      EXPECT_GE(f.supports[0].centre.z(), 0.4 - 1e-9);
      EXPECT_LE(f.supports[0].centre.z(), 1.1 + 1e-9);
    }
    if (f.kind == "shelf") {
      EXPECT_GE(f.supports.size(), 2u);
      EXPECT_LE(f.supports.size(), 6u);
    }
  }
}

TEST(Episode, FramesRepeatPerSeedSeeTheObjectsAndTheSceneEndsAfterTheFailures) {
  EpisodeConfig config;
  config.objects = 2;
  Episode a(config, 4, 0), b(config, 4, 0), other(config, 4, 1);
  const auto fa = a.next_frame(), fb = b.next_frame(), fo = other.next_frame();
  EXPECT_TRUE(fa.T_world_camera.isApprox(fb.T_world_camera));
  EXPECT_EQ(cv::countNonZero(fa.image.mask != fb.image.mask), 0);
  EXPECT_FALSE(fa.T_world_camera.isApprox(fo.T_world_camera));
  EXPECT_EQ(a.initial_objects(), 2);
  EXPECT_FALSE(a.ever_visible().empty());
  for (int id : a.ever_visible()) EXPECT_GE(id, 2);
  EXPECT_FALSE(a.done());
  a.record_failure();
  EXPECT_FALSE(a.done());
  a.record_failure();
  EXPECT_TRUE(a.done()) << "tabletop: next scene after 2 consecutive failures";
}

TEST(Episode, DomesticScenesLookAtOccupiedSupportsAndEndAfterFiveFailures) {
  EpisodeConfig config;
  config.protocol = Protocol::Domestic;
  config.max_consecutive_failures = default_max_failures(Protocol::Domestic);
  EXPECT_EQ(config.max_consecutive_failures, 5);
  EXPECT_EQ(parse_protocol("domestic"), Protocol::Domestic);
  EXPECT_THROW(parse_protocol("kitchen"), std::invalid_argument);
  int seen = 0;
  for (int k = 0; k < 4; ++k) {
    Episode e(config, 9, k);
    EXPECT_NE(e.kind(), "tabletop");
    EXPECT_EQ(e.initial_objects(), static_cast<int>(e.domestic().objects.size()));
    EXPECT_GE(e.initial_objects(), 1);
    for (int i = 0; i < 3; ++i) e.next_frame();
    seen += !e.ever_visible().empty();
    for (int i = 0; i < 4; ++i) e.record_failure();
    EXPECT_FALSE(e.done());
    e.record_failure();
    EXPECT_TRUE(e.done());
  }
  EXPECT_GE(seen, 3) << "robot-held cameras see the objects of most scenes within three views";
}

}  // namespace
}  // namespace graspd::sim
