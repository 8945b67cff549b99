// Tabletop and domestic scenes settled in physics (thesis algorithm 5.1) and the robot-based
// camera sampler (thesis §5.2.2): scene invariants, seed determinism, the camera's ranges.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "graspd/sim/furniture.hpp"
#include "graspd/sim/settle.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::sim {
namespace {

// m: compliant contact rests objects 0.5-1.5 mm inside the support (measured).
constexpr double kRestTolerance = 0.003;
constexpr double kIntersectionTolerance = 0.002;

Eigen::AlignedBox3f world_bounds(const SceneObject& o) { return o.mesh.transformed(o.T_world_object).bounds(); }

bool inside(const SupportSurface& s, const Eigen::Vector3f& p) {
  const Eigen::Vector2d local = Eigen::Rotation2Dd(-s.yaw) * (p.head<2>().cast<double>() - s.centre.head<2>());
  return std::abs(local.x()) <= 0.5 * s.size.x() + 1e-6 && std::abs(local.y()) <= 0.5 * s.size.y() + 1e-6;
}

/// Every object inside its support's rectangle, none intersecting another or the furniture; with
/// `on_support`, every lowest point at its support's height.
void expect_valid(const std::vector<SceneObject>& objects, const std::vector<const SupportSurface*>& supports,
                  const std::vector<TriangleMesh>& furniture, bool on_support, const std::string& what) {
  const std::vector<bool> hit = find_intersecting(objects, furniture, kIntersectionTolerance);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const SupportSurface& s = *supports[i];
    const Eigen::AlignedBox3f b = world_bounds(objects[i]);
    if (on_support) {
      EXPECT_NEAR(b.min().z(), s.centre.z(), kRestTolerance) << what << " object " << i << " " << objects[i].shape;
    } else {
      EXPECT_GE(b.min().z(), s.centre.z() - kRestTolerance) << what << " object " << i;
    }
    EXPECT_LT(b.max().z(), s.centre.z() + s.clearance) << what << " object " << i;
    EXPECT_TRUE(inside(s, b.center())) << what << " object " << i;
    EXPECT_FALSE(hit[i]) << what << " object " << i << " intersects";
  }
}

void expect_identical(const std::vector<SceneObject>& a, const std::vector<SceneObject>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].shape, b[i].shape);
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_TRUE(a[i].T_world_object.matrix() == b[i].T_world_object.matrix()) << "object " << i;
  }
}

SupportSurface tabletop_workspace(const TabletopScene& s) {
  return {s.workspace_centre, {s.workspace_size, s.workspace_size}, 0.0};
}

std::vector<TriangleMesh> table_meshes(const TabletopScene& s) { return {s.table.transformed(s.T_world_table)}; }

void print_stats(const std::string& what, const PlacementStats& p, double wall_s) {
  std::printf("%s: %d of %d objects in %d attempts (no room %d, moving %d, left %d, intersecting %d), settling %.2f s, "
              "scene %.2f s wall\n",
              what.c_str(), p.placed, p.requested, p.attempts, p.no_room, p.moving, p.left_workspace, p.intersecting,
              p.settle_wall_time_s, wall_s);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(Tabletop, SettledObjectsRestInTheWorkspaceWithoutIntersectingAndRepeatPerSeed) {
  for (const int n : {1, 5}) {
    for (uint64_t seed : {1u, 2u, 3u}) {
      const auto start = std::chrono::steady_clock::now();
      const TabletopScene s = make_tabletop_scene(n, seed);
      print_stats("tabletop n=" + std::to_string(n) + " seed " + std::to_string(seed), s.placement, seconds_since(start));
      EXPECT_EQ(static_cast<int>(s.objects.size()), n) << "seed " << seed;
      EXPECT_EQ(s.placement.placed, static_cast<int>(s.objects.size()));
      const SupportSurface ws = tabletop_workspace(s);
      expect_valid(s.objects, std::vector<const SupportSurface*>(s.objects.size(), &ws), table_meshes(s), true,
                   "seed " + std::to_string(seed));
      for (std::size_t i = 0; i < s.objects.size(); ++i) EXPECT_EQ(s.objects[i].id, 2 + i);
      if (n == 5 && seed == 1) expect_identical(s.objects, make_tabletop_scene(n, seed).objects);
    }
  }
}

TEST(Tabletop, PilesPlaceObjectsDenserThanPacked) {
  // Objects dropped over others mostly slide or roll off the (rounded, welded) objects below: the
  // piles come out as dense single layers whose footprints overlap, which packed scenes forbid.
  PlacementOptions pile;
  pile.pile = true;
  const auto start = std::chrono::steady_clock::now();
  const TabletopScene s = make_tabletop_scene(6, 1, pile);
  print_stats("tabletop pile n=6 seed 1", s.placement, seconds_since(start));
  EXPECT_GE(s.objects.size(), 5u) << "a pile keeps most of its objects";
  const SupportSurface ws = tabletop_workspace(s);
  expect_valid(s.objects, std::vector<const SupportSurface*>(s.objects.size(), &ws), table_meshes(s), false, "pile");
  int overlapping = 0;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const Eigen::AlignedBox3f a = world_bounds(s.objects[i]), b = world_bounds(s.objects[j]);
      overlapping += (a.center() - b.center()).head<2>().norm() <
                     0.5f * (a.sizes().head<2>().norm() + b.sizes().head<2>().norm()) + 0.01f;
    }
  }
  EXPECT_GT(overlapping, 0);
  expect_identical(s.objects, make_tabletop_scene(6, 1, pile).objects);
}

TEST(Domestic, SettledObjectsRestOnTheirSupportsWithoutIntersectingAndRepeatPerSeed) {
  int requested = 0, placed = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const auto start = std::chrono::steady_clock::now();
    const DomesticScene s = make_domestic_scene(seed);
    print_stats("domestic " + s.furniture.kind + " seed " + std::to_string(seed), s.placement, seconds_since(start));
    EXPECT_GE(s.placement.requested, 1);
    EXPECT_LE(s.placement.requested, 100);
    EXPECT_EQ(s.placement.placed, static_cast<int>(s.objects.size()));
    EXPECT_LE(s.placement.attempts, 2 * s.placement.requested) << "alg. 5.1: at most 2 n_o attempts";
    ASSERT_EQ(s.support_of.size(), s.objects.size());
    std::vector<const SupportSurface*> supports;
    for (const std::size_t k : s.support_of) supports.push_back(&s.furniture.supports[k]);
    expect_valid(s.objects, supports, s.furniture.parts, true, s.furniture.kind + " seed " + std::to_string(seed));
    requested += s.placement.requested;
    placed += s.placement.placed;
    if (seed == 1) expect_identical(s.objects, make_domestic_scene(seed).objects);
  }
  // Rejected objects are resampled: the counts stay close to those sampled.
  EXPECT_GE(placed, 0.8 * requested);
}

TEST(Placement, HalfOfTheObjectsAreRotatedAndTheRestUpright) {
  PlacementOptions fast;
  fast.settle = false;
  int rotated = 0, total = 0;
  for (uint64_t seed = 1; seed <= 150; ++seed) {
    const DomesticScene s = make_domestic_scene(seed, fast);
    for (const auto& o : s.objects) {
      rotated += std::abs(o.T_world_object.linear()(2, 2)) < 1 - 1e-6f;  // upright: z axis exactly vertical
      ++total;
      EXPECT_NEAR(world_bounds(o).min().z(), s.furniture.supports[s.support_of[&o - s.objects.data()]].centre.z(), 1e-4);
    }
  }
  ASSERT_GT(total, 400);
  const double fraction = static_cast<double>(rotated) / total;
  EXPECT_NEAR(fraction, 0.5, 0.06) << rotated << " of " << total;
  PlacementOptions upright = fast;
  upright.rotated_fraction = 0;
  for (const auto& o : make_tabletop_scene(5, 1, upright).objects) EXPECT_FLOAT_EQ(o.T_world_object.linear()(2, 2), 1);
}

/// Whether the ray from `origin` along `direction` passes through the box of `s` dilated by
/// `dilation` in x-y, from `below` under to `above` over its height (slab test, support frame).
bool ray_hits_region(const SupportSurface& s, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                     double dilation, double below, double above) {
  const Eigen::Matrix3d R_local_world = Eigen::AngleAxisd(-s.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d o = R_local_world * (origin - s.centre), d = R_local_world * direction;
  const Eigen::Vector3d lo(-0.5 * s.size.x() - dilation, -0.5 * s.size.y() - dilation, -below);
  const Eigen::Vector3d hi(0.5 * s.size.x() + dilation, 0.5 * s.size.y() + dilation, above);
  double t0 = 0, t1 = 1e9;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    double a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1 + 1e-9;
}

TEST(Domestic, RobotCamerasKeepTheThesisRangesAndClearOfWalls) {
  PlacementOptions no_objects;
  no_objects.settle = false;
  const RobotCameraRanges r;
  std::mt19937_64 rng(9);
  int with_walls = 0, samples = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const Furniture f = make_domestic_scene(seed, no_objects).furniture;
    EXPECT_EQ(f.walls.empty(), !f.against_wall) << f.kind;
    const auto outline = footprint_outline(f);
    for (const auto& target : f.supports) {
      for (int k = 0; k < 10; ++k, ++samples) {
        const Eigen::Isometry3d T = robot_camera_pose(f, target, rng);
        const Eigen::Vector3d p = T.translation();
        EXPECT_GE(p.z(), r.min_height - 1e-9);
        EXPECT_LE(p.z(), r.max_height + 1e-9);
        const double d = distance_to_outline(outline, p.head<2>());
        EXPECT_GE(d, r.min_distance - 1e-9) << f.kind;
        EXPECT_LE(d, r.max_distance + 1e-9) << f.kind;
        for (const auto& wall : f.walls) {
          EXPECT_GE(wall.distance(p), r.min_wall_distance) << f.kind;
          for (const auto& part : f.parts)
            for (const auto& v : part.vertices) EXPECT_GT(wall.distance(p), wall.distance(v.cast<double>())) << "in front";
        }
        with_walls += !f.walls.empty();
        EXPECT_TRUE(T.linear().isUnitary(1e-9));
        EXPECT_NEAR(T.linear().col(0).z(), 0, 1e-9) << "image rows horizontal";
        EXPECT_TRUE(ray_hits_region(target, p, T.linear().col(2), r.look_dilation, r.look_below, r.look_above))
            << f.kind << ": the optical axis misses the look-to region";
      }
    }
  }
  EXPECT_GT(with_walls, 50);
  EXPECT_GT(samples, 400);
}

TEST(Domestic, TheRobotStandsUpToTheFurnitureOnTheCamerasLineOfSightAndSquareToATable) {
  PlacementOptions no_objects;
  no_objects.settle = false;
  std::mt19937_64 rng(4);
  const double radius = 0.27, clearance = 0.05;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const Furniture f = make_domestic_scene(seed, no_objects).furniture;
    const auto outline = footprint_outline(f);
    const Eigen::Isometry3d camera = robot_camera_pose(f, f.supports[0], rng);
    const Eigen::Isometry3d base = robot_base_pose(f, camera, radius, clearance);
    const Eigen::Vector2d at = base.translation().head<2>();
    EXPECT_EQ(base.translation().z(), 0);
    EXPECT_NEAR(base.linear().col(2).z(), 1, 1e-12) << "upright";
    // Facing along the camera's horizontal line of sight, standing on it.
    const Eigen::Vector2d view = camera.linear().col(2).head<2>().normalized();
    EXPECT_NEAR(base.linear().col(0).head<2>().dot(view), 1, 1e-9) << f.kind;
    const Eigen::Vector2d off = at - camera.translation().head<2>();
    EXPECT_NEAR(off.x() * view.y() - off.y() * view.x(), 0, 1e-9) << f.kind;
    // Clear of the footprint and the walls, and no more than a 1 cm step farther than it need be.
    const double d = distance_to_outline(outline, at);
    EXPECT_GE(d, radius + clearance - 1e-9) << f.kind;
    EXPECT_LT(distance_to_outline(outline, at + 0.011 * view), radius + clearance) << f.kind << ": could come closer";
    for (const auto& wall : f.walls) EXPECT_GE(wall.distance({at.x(), at.y(), 0}), radius + clearance) << f.kind;
  }
  // At a table: in front of its near edge, facing the workspace.
  const TabletopScene table = make_tabletop_scene(1, 3);
  const Eigen::Isometry3d base = robot_base_pose(table, radius, clearance);
  EXPECT_TRUE(base.linear().isIdentity(1e-12));
  double near_edge = 1e9;
  for (const auto& v : table.table.vertices) near_edge = std::min(near_edge, double((table.T_world_table * v).x()));
  EXPECT_NEAR(base.translation().x(), near_edge - radius - clearance, 1e-9);
  EXPECT_LT(base.translation().x(), table.workspace_centre.x());
  // On the side a camera looks from: square to the edge the line from the centre to the camera
  // leaves the table through, in front of the centre, clear of the table top by exactly what it
  // needs.
  Eigen::AlignedBox2d top;
  for (const auto& v : table.table.vertices) top.extend((table.T_world_table * v).cast<double>().head<2>());
  const Eigen::Vector2d centre = table.workspace_centre.head<2>();
  // Thetas towards -x, +y (across a corner's diagonal: nearer the long edge), +x and -y.
  const std::vector<std::pair<double, Eigen::Vector2d>> sides{
      {M_PI + 0.3, -Eigen::Vector2d::UnitX()}, {M_PI / 2 + 0.6, Eigen::Vector2d::UnitY()},
      {0.2, Eigen::Vector2d::UnitX()}, {-M_PI / 2 - 0.5, -Eigen::Vector2d::UnitY()}};
  for (const auto& [theta, outward] : sides) {
    const Eigen::Isometry3d camera = camera_on_sphere(table.workspace_centre, 0.6, M_PI / 3, theta);
    const Eigen::Isometry3d at = robot_base_pose(table, camera, radius, clearance);
    const Eigen::Vector2d p = at.translation().head<2>();
    EXPECT_NEAR(at.linear().col(0).head<2>().dot(-outward), 1, 1e-9) << theta << ": faces the table squarely";
    EXPECT_NEAR((p - centre).normalized().dot(outward), 1, 1e-9) << theta << ": in front of the centre";
    EXPECT_NEAR(top.exteriorDistance(p), radius + clearance, 1e-9) << theta;
    EXPECT_GT((camera.translation().head<2>() - centre).dot(outward), 0) << theta << ": on the camera's side";
  }
}

TEST(Furniture, OutlineIsTheConvexFootprintAndDistancesAreEuclidean) {
  Furniture f;
  f.parts.push_back(make_box({2, 1, 1}));  // x in [-1, 1], y in [-0.5, 0.5]
  const auto outline = footprint_outline(f);
  ASSERT_EQ(outline.size(), 4u);
  EXPECT_EQ(distance_to_outline(outline, {0.2, 0.1}), 0);
  EXPECT_NEAR(distance_to_outline(outline, {1.5, 0}), 0.5, 1e-9);
  EXPECT_NEAR(distance_to_outline(outline, {0, -1.5}), 1.0, 1e-9);
  EXPECT_NEAR(distance_to_outline(outline, {1.3, 0.9}), 0.5, 1e-9);  // beyond a corner
  const WallPlane wall{{0, 0.5, 0}, {0, -1, 0}};
  EXPECT_NEAR(wall.distance({3, -0.5, 1}), 1.0, 1e-12);
}

}  // namespace
}  // namespace graspd::sim
