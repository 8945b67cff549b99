// Settling dropped objects in physics (settle.hpp) on hand-made supports.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <gtest/gtest.h>

#include "graspd/sim/settle.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::sim {
namespace {

constexpr double kHeight = 0.72;

SupportSurface workspace() { return {{0.6, 0, kHeight}, {0.3, 0.3}, 0.0}; }

/// The 4 cm table top under the workspace as a world-frame mesh.
std::vector<TriangleMesh> table() {
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.translation() = Eigen::Vector3f(0.6f, 0, static_cast<float>(kHeight) - 0.02f);
  return {make_box({1.0f, 0.8f, 0.04f}).transformed(T)};
}

/// A mesh whose lowest point is `drop` above the support at (x, y), rotated by R.
SceneObject dropped(TriangleMesh mesh, double x, double y, const Eigen::Matrix3f& R = Eigen::Matrix3f::Identity(),
                    double drop = 0.01) {
  SceneObject o;
  o.shape = "test";
  o.mesh = std::move(mesh);
  o.T_world_object.linear() = R;
  const float lowest = o.mesh.transformed(o.T_world_object).bounds().min().z();
  o.T_world_object.translation() = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y),
                                                   static_cast<float>(kHeight + drop) - lowest);
  return o;
}

float lowest_point(const SceneObject& o, const Eigen::Isometry3f& T) { return o.mesh.transformed(T).bounds().min().z(); }

TEST(Settle, ConfigValidation) {
  EXPECT_TRUE(SettleConfig{}.validate().empty());
  SettleConfig c;
  c.duration = 0;
  c.dynamic_friction = 0.9;
  EXPECT_EQ(c.validate().size(), 2u);
  EXPECT_THROW(settle_objects({}, workspace(), {}, {}, c), std::invalid_argument);
}

TEST(Settle, DroppedBoxComesToRestOnTheSupport) {
  const SceneObject box = dropped(make_box({0.05f, 0.05f, 0.1f}), 0.6, 0);
  const SettleReport r = settle_objects({box}, workspace(), {}, table(), SettleConfig{});
  ASSERT_EQ(r.objects.size(), 1u);
  const SettleOutcome& o = r.objects.front();
  EXPECT_TRUE(o.accepted()) << o.verdict();
  EXPECT_NEAR(lowest_point(box, o.T_world_object), kHeight, 1e-3);
  EXPECT_LT(r.sim_time, 1.0) << "resting is detected before the 3 s limit";
  EXPECT_LT(o.linear_speed, 0.01);
  // Upright and where it was dropped.
  EXPECT_GT(o.T_world_object.linear()(2, 2), 0.999f);
  EXPECT_LT((o.T_world_object.translation().head<2>() - box.T_world_object.translation().head<2>()).norm(), 2e-3f);
}

TEST(Settle, TiltedCylinderFallsOverAndRests) {
  const Eigen::Matrix3f R = Eigen::AngleAxisf(0.5f, Eigen::Vector3f::UnitX()).toRotationMatrix();
  const SceneObject c = dropped(make_cylinder(0.025f, 0.1f, 16), 0.6, 0, R);
  const SettleReport r = settle_objects({c}, workspace(), {}, table(), SettleConfig{});
  const SettleOutcome& o = r.objects.front();
  EXPECT_TRUE(o.accepted()) << o.verdict() << " at " << o.linear_speed << " m/s";
  EXPECT_NEAR(lowest_point(c, o.T_world_object), kHeight, 1.5e-3);
  // Lying on its side or standing on its base: the axis ends vertical or horizontal.
  const float axis_z = std::abs(o.T_world_object.linear()(2, 2));
  EXPECT_TRUE(axis_z > 0.99f || axis_z < 0.05f) << axis_z;
}

TEST(Settle, RandomlyRotatedBoxesFallOntoAFace) {
  std::mt19937_64 rng(4);
  std::normal_distribution<float> n01;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Matrix3f R = Eigen::Quaternionf(n01(rng), n01(rng), n01(rng), n01(rng)).normalized().toRotationMatrix();
    const SceneObject box = dropped(make_box({0.04f, 0.06f, 0.09f}), 0.6, 0, R);
    const SettleOutcome o = settle_objects({box}, workspace(), {}, table(), SettleConfig{}).objects.front();
    EXPECT_TRUE(o.accepted()) << o.verdict();
    EXPECT_GT(o.T_world_object.linear().cwiseAbs().row(2).maxCoeff(), 0.999f) << "one axis vertical: on a face";
    EXPECT_NEAR(lowest_point(box, o.T_world_object), kHeight, 1.5e-3);
  }
}

TEST(Settle, ObjectsBeyondTheWorkspaceOrInsideOthersAreRejected) {
  const SceneObject outside = dropped(make_box({0.04f, 0.04f, 0.04f}), 0.6 + 0.2, 0);
  const SceneObject a = dropped(make_box({0.04f, 0.04f, 0.04f}), 0.6, 0);
  const SceneObject b = dropped(make_box({0.04f, 0.04f, 0.04f}), 0.6 + 0.01, 0.01);  // 3 cm deep inside a
  const SettleReport r = settle_objects({outside, a, b}, workspace(), {}, table(), SettleConfig{});
  EXPECT_TRUE(r.objects[0].left_workspace);
  EXPECT_FALSE(r.objects[0].intersects);
  EXPECT_TRUE(r.objects[1].intersects || r.objects[2].intersects);
  EXPECT_EQ(r.objects[0].verdict(), "left the workspace");
}

TEST(Settle, ObjectsInsideTheFurnitureAreRejectedAndStackedOnesAccepted) {
  // A wall 5 cm into which the box is dropped half-way.
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.translation() = Eigen::Vector3f(0.6f, 0.1f, static_cast<float>(kHeight) + 0.2f);
  std::vector<TriangleMesh> furniture = table();
  furniture.push_back(make_box({0.3f, 0.02f, 0.4f}).transformed(T));
  const SceneObject in_wall = dropped(make_box({0.04f, 0.04f, 0.04f}), 0.6, 0.1);
  EXPECT_TRUE(settle_objects({in_wall}, workspace(), {}, furniture, SettleConfig{}).objects.front().intersects);

  // A box dropped onto a welded one rests on it without intersecting it.
  SceneObject base = dropped(make_box({0.08f, 0.08f, 0.04f}), 0.5, -0.05, Eigen::Matrix3f::Identity(), 0);
  SceneObject top = dropped(make_box({0.04f, 0.04f, 0.04f}), 0.5, -0.05, Eigen::Matrix3f::Identity(), 0.05);
  const SettleReport r = settle_objects({top}, workspace(), {base}, table(), SettleConfig{});
  EXPECT_TRUE(r.objects.front().accepted()) << r.objects.front().verdict();
  EXPECT_NEAR(lowest_point(top, r.objects.front().T_world_object), kHeight + 0.04, 1.5e-3);
}

TEST(Settle, SameInputsGiveIdenticalPoses) {
  const Eigen::Matrix3f R = Eigen::Quaternionf(0.9f, 0.3f, -0.2f, 0.1f).normalized().toRotationMatrix();
  const std::vector<SceneObject> objects = {dropped(make_ellipsoid({0.03f, 0.02f, 0.04f}, 10, 16), 0.6, 0, R),
                                            dropped(make_capsule(0.02f, 0.05f, 5, 16), 0.5, 0.05, R)};
  const SettleReport a = settle_objects(objects, workspace(), {}, table(), SettleConfig{});
  const SettleReport b = settle_objects(objects, workspace(), {}, table(), SettleConfig{});
  for (std::size_t i = 0; i < objects.size(); ++i) {
    EXPECT_TRUE(a.objects[i].T_world_object.matrix() == b.objects[i].T_world_object.matrix()) << i;
  }
  EXPECT_EQ(a.sim_time, b.sim_time);
}

/// A measurement, not a test (run with --gtest_also_run_disabled_tests; ~12 s): prints the wall
/// time of each integrator, one system for six objects against one system per object, and checks
/// they all rest. Never asserts wall-clock limits.
TEST(Settle, DISABLED_IntegratorsAndGroupingTimings) {
  std::mt19937_64 rng(3);
  std::vector<SceneObject> objects;
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < 6; ++i) {
    const Eigen::Matrix3f R = Eigen::Quaternionf(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    objects.push_back(dropped(random_object(rng).mesh, 0.5 + 0.1 * (i % 3), -0.05 + 0.1 * (i / 3), R));
  }
  for (const auto kind : {SettleIntegrator::CpodesBdf, SettleIntegrator::RungeKuttaMerson,
                          SettleIntegrator::SemiExplicitEuler2}) {
    SettleConfig c;
    c.integrator = kind;
    const SettleReport together = settle_objects(objects, workspace(), {}, table(), c);
    double separate = 0, separate_sim = 0;
    int resting = 0;
    for (const auto& o : objects) {
      const SettleReport r = settle_objects({o}, workspace(), {}, table(), c);
      separate += r.wall_time_s;
      separate_sim += r.sim_time;
      resting += !r.objects.front().moving;
    }
    std::printf("integrator %d: 6 objects in one system %.3f s wall (%.2f s simulated), one system each %.3f s "
                "wall (%.2f s simulated in all), %d of 6 resting\n",
                static_cast<int>(kind), together.wall_time_s, together.sim_time, separate, separate_sim, resting);
    EXPECT_EQ(resting, 6);
  }
}

}  // namespace
}  // namespace graspd::sim
