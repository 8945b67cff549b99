// The procedural object shapes: closed, outward, free of self-intersections, with their volume,
// their bounds and a triangle count the elastic-foundation contact can afford.
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "graspd/sim/mesh.hpp"

namespace graspd::sim {
namespace {

/// Budget per procedural object (a 1,472-triangle ellipsoid took up to 65 s per grasp trial).
constexpr size_t kTriangleBudget = 400;

/// Area of a regular n-gon of circumradius 1: the lathed shapes' cross-sections.
double ngon_area(int n) { return 0.5 * n * std::sin(2 * M_PI / n); }

/// Whether segment pq crosses triangle abc (Moller-Trumbore, endpoints excluded).
bool segment_crosses(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                     const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d d = q - p, e1 = b - a, e2 = c - a, h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-18) return false;  // parallel: coplanar contact is not a crossing here
  const Eigen::Vector3d s = p - a;
  const double u = s.dot(h) / det;
  const Eigen::Vector3d k = s.cross(e1);
  const double v = d.dot(k) / det, t = e2.dot(k) / det;
  constexpr double kEps = 1e-9;
  return u > kEps && v > kEps && u + v < 1 - kEps && t > kEps && t < 1 - kEps;
}

/// True when no edge of the mesh passes through a triangle it does not touch.
bool self_intersects(const TriangleMesh& m) {
  for (const auto& edge_face : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int i = edge_face[k], j = edge_face[(k + 1) % 3];
      for (const auto& t : m.triangles) {
        if ((t.array() == i).any() || (t.array() == j).any()) continue;
        if (segment_crosses(m.vertices[i].cast<double>(), m.vertices[j].cast<double>(), m.vertices[t[0]].cast<double>(),
                            m.vertices[t[1]].cast<double>(), m.vertices[t[2]].cast<double>())) {
          return true;
        }
      }
    }
  }
  return false;
}

/// Closed, outward (positive volume), not self-intersecting, within budget, centred on its box.
void expect_solid(const TriangleMesh& m, const std::string& name) {
  EXPECT_TRUE(m.is_closed()) << name;
  EXPECT_GT(m.volume(), 0.0) << name << ": faces point inwards";
  EXPECT_FALSE(self_intersects(m)) << name;
  EXPECT_LE(m.triangles.size(), kTriangleBudget) << name;
  EXPECT_LT(m.bounds().center().norm(), 1e-6f) << name << ": object frame off the bounding-box centre";
}

TEST(Mesh, IsClosedRejectsHolesAndFlippedFaces) {
  TriangleMesh box = make_box({0.1f, 0.1f, 0.1f});
  EXPECT_TRUE(box.is_closed());
  TriangleMesh flipped = box;
  std::swap(flipped.triangles[3][0], flipped.triangles[3][1]);
  EXPECT_FALSE(flipped.is_closed());
  TriangleMesh open = box;
  open.triangles.pop_back();
  EXPECT_FALSE(open.is_closed());
  EXPECT_FALSE(TriangleMesh{}.is_closed());
}

TEST(Mesh, SelfIntersectionCheckSeesOverlappingParts) {
  TriangleMesh two = make_box({0.1f, 0.1f, 0.1f});
  const TriangleMesh other =
      make_box({0.1f, 0.1f, 0.1f}).transformed(Eigen::Isometry3f(Eigen::Translation3f(0.05f, 0.02f, 0.03f)));
  const int offset = static_cast<int>(two.vertices.size());
  two.vertices.insert(two.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles) two.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  EXPECT_TRUE(two.is_closed()) << "two closed parts";
  EXPECT_TRUE(self_intersects(two));
  EXPECT_FALSE(self_intersects(make_box({0.1f, 0.1f, 0.1f})));
}

TEST(Mesh, MugIsOneSolidCupWithAHandle) {
  const float r = 0.04f, h = 0.10f, wall = 0.005f, bottom = 0.008f, reach = 0.025f;
  const TriangleMesh mug = make_mug(r, h, wall, bottom, reach);
  expect_solid(mug, "mug");
  EXPECT_EQ(mug.triangles.size(), 300u);
  // Cup: exact for the 16-gon; handle: its cross-section along the half ellipse's length.
  const double cup = ngon_area(16) * (r * r * h - (r - wall) * (r - wall) * (h - bottom));
  const double a = reach, b = 0.25 * h;  // the handle's path: holes at 30 % and 80 % of the height
  const double half_ellipse = M_PI / 2 * (3 * (a + b) - std::sqrt((3 * a + b) * (a + 3 * b)));  // Ramanujan
  const double handle = 2 * r * std::sin(M_PI / 16) * wall * half_ellipse;
  EXPECT_NEAR(mug.volume(), cup + handle, 0.03 * (cup + handle));
  const Eigen::Vector3f size = mug.bounds().sizes();
  EXPECT_NEAR(size.z(), h, 1e-6);
  EXPECT_NEAR(size.y(), 2 * r, 0.02 * 2 * r);
  EXPECT_NEAR(size.x(), 2 * r + reach + 0.5f * wall, 0.02 * (2 * r + reach));
}

TEST(Mesh, BowlIsAThickHemisphericalShellWithAFlatBase) {
  const float r = 0.06f, h = 0.056f, wall = 0.006f, inner = r - wall;
  const TriangleMesh bowl = make_bowl(r, h, wall);
  expect_solid(bowl, "bowl");
  EXPECT_EQ(bowl.triangles.size(), 352u);
  const double analytic = M_PI * (r * r * h - h * h * h / 3) - 2.0 / 3.0 * M_PI * inner * inner * inner;
  EXPECT_NEAR(make_bowl(r, h, wall, 24, 64).volume(), analytic, 0.02 * analytic);
  const Eigen::Vector3f size = bowl.bounds().sizes();
  EXPECT_NEAR(size.x(), 2 * r, 1e-6);
  EXPECT_NEAR(size.y(), 2 * r, 1e-6);
  EXPECT_NEAR(size.z(), h, 1e-6);
  EXPECT_THROW(make_bowl(r, r - wall, wall), std::invalid_argument) << "no floor";
}

/// The longest edge of any triangle.
float longest_edge(const TriangleMesh& m) {
  float longest = 0;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) longest = std::max(longest, (m.vertices[t[k]] - m.vertices[t[(k + 1) % 3]]).norm());
  }
  return longest;
}

TEST(Mesh, LAndTShapesAreExtrudedBarsOnAFineGrid) {
  const Eigen::Vector2f size(0.12f, 0.09f);
  const float w = 0.03f, t = 0.02f, max_edge = 0.02f;
  const double area = w * size.x() + w * (size.y() - w);
  for (const auto& [name, m] : {std::pair{"L", make_l_shape(size, w, t)}, std::pair{"T", make_t_shape(size, w, t)}}) {
    expect_solid(m, name);
    EXPECT_NEAR(m.volume(), area * t, 1e-9) << name;
    EXPECT_TRUE(m.bounds().sizes().isApprox(Eigen::Vector3f(size.x(), size.y(), t), 1e-6f)) << name;
    EXPECT_LE(longest_edge(m), std::sqrt(2.0f) * max_edge + 1e-6f) << name << ": a cell's diagonal at most";
  }
  EXPECT_EQ(make_l_shape(size, w, t).triangles.size(), 128u);
  EXPECT_EQ(make_t_shape(size, w, t).triangles.size(), 140u);
  // The largest of the procedural catalog's L and T stay within the budget.
  EXPECT_LE(make_l_shape({0.14f, 0.14f}, 0.02f, 0.04f).triangles.size(), kTriangleBudget);
  EXPECT_LE(make_t_shape({0.14f, 0.12f}, 0.02f, 0.04f).triangles.size(), kTriangleBudget);
}

/// Whether every vertex lies on or behind every face's plane.
bool convex(const TriangleMesh& m) {
  for (const auto& t : m.triangles) {
    const Eigen::Vector3f a = m.vertices[t[0]];
    const Eigen::Vector3f n = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a).normalized();
    for (const auto& v : m.vertices) {
      if (n.dot(v - a) > 1e-5f) return false;
    }
  }
  return true;
}

TEST(Mesh, EvolvedShapesGrowLobesWithComplexityAndRepeatPerSeed) {
  const float size = 0.07f;
  int concave_at_top_level = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    std::array<double, kMaxEvolvedComplexity + 1> fill{};
    for (int level = 0; level <= kMaxEvolvedComplexity; ++level) {
      const std::string name = "evolved " + std::to_string(level) + " seed " + std::to_string(seed);
      const TriangleMesh m = make_evolved(level, seed, size);
      expect_solid(m, name);
      EXPECT_EQ(m.triangles.size(), 320u);
      const Eigen::Vector3f extent = m.bounds().sizes();
      EXPECT_NEAR(extent.maxCoeff(), size, 1e-6f) << name;
      // Plausible for a blob: more than a tenth of its box, less than the ellipsoid in it.
      const double box = extent.cast<double>().prod();
      EXPECT_GT(m.volume(), 0.1 * box) << name;
      EXPECT_LT(m.volume(), M_PI / 6 * box * 1.01) << name;
      fill[level] = m.volume() / box;
      if (level == 0) {
        EXPECT_TRUE(convex(m)) << name;
      }
      if (level == kMaxEvolvedComplexity) concave_at_top_level += !convex(m);
    }
    // Lobes and dents leave more of the bounding box empty than the ellipsoid does.
    EXPECT_LT(fill[kMaxEvolvedComplexity], fill[0] - 0.05) << "seed " << seed;
    const TriangleMesh a = make_evolved(3, seed, size), b = make_evolved(3, seed, size);
    ASSERT_EQ(a.vertices.size(), b.vertices.size());
    for (size_t i = 0; i < a.vertices.size(); ++i) ASSERT_EQ(a.vertices[i], b.vertices[i]);
  }
  EXPECT_EQ(concave_at_top_level, 4);
  EXPECT_FALSE(make_evolved(3, 1, size).vertices[5].isApprox(make_evolved(3, 2, size).vertices[5]));
}

TEST(ConvexHull, IsClosedOutwardAndHoldsEveryPoint) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 500; ++i) {
    Eigen::Vector3f p(u(rng), u(rng), u(rng));
    if (p.norm() <= 1) points.push_back(0.03f * p);
  }
  const TriangleMesh hull = convex_hull(points);
  EXPECT_TRUE(hull.is_closed());
  EXPECT_TRUE(convex(hull));
  EXPECT_LT(hull.volume(), 4.0 / 3 * M_PI * 0.03 * 0.03 * 0.03);
  EXPECT_GT(hull.volume(), 0.6 * 4.0 / 3 * M_PI * 0.03 * 0.03 * 0.03);
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3f a = hull.vertices[t[0]];
    const Eigen::Vector3f n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a).normalized();
    for (const auto& p : points) EXPECT_LE(n.dot(p - a), 1e-6f);
  }
  // A box's corners, its face centres and its centre: the 12 triangles of the box.
  TriangleMesh box = make_box({0.02f, 0.03f, 0.04f});
  std::vector<Eigen::Vector3f> box_points = box.vertices;
  box_points.emplace_back(0, 0, 0.02f);
  box_points.emplace_back(0, 0, 0);
  const TriangleMesh box_hull = convex_hull(box_points);
  EXPECT_TRUE(box_hull.is_closed());
  EXPECT_EQ(box_hull.triangles.size(), 12u);
  EXPECT_NEAR(box_hull.volume(), 0.02 * 0.03 * 0.04, 1e-9);
  // No volume: no hull.
  EXPECT_TRUE(convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5f, 0.5f, 0}}).triangles.empty());
  EXPECT_TRUE(convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).triangles.empty());
}

TEST(ClosedForContact, OpenPartsGetTheirHullAndFlatOnesAreLeftOut) {
  const TriangleMesh box = make_box({0.04f, 0.04f, 0.04f});
  const auto as_is = closed_for_contact(box);
  ASSERT_TRUE(as_is);
  EXPECT_EQ(as_is->repair, "");
  EXPECT_EQ(as_is->mesh.triangles.size(), 12u);

  TriangleMesh open = box;
  open.triangles.pop_back();  // a hole
  const auto hull = closed_for_contact(open);
  ASSERT_TRUE(hull);
  EXPECT_TRUE(hull->mesh.is_closed());
  EXPECT_NEAR(hull->mesh.volume(), box.volume(), 1e-9);
  EXPECT_EQ(hull->repair, "not closed (3 open edges): its convex hull is used for contact");

  // Parts: a closed box, an open one, a flat square.
  TriangleMesh parts = box;
  parts.append_parts(open.transformed(Eigen::Isometry3f(Eigen::Translation3f(0.1f, 0, 0))));
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {0.01f, 0, 0}, {0.01f, 0.01f, 0}, {0, 0.01f, 0}};
  flat.triangles = {{0, 1, 2}, {0, 2, 3}};
  parts.append_parts(flat);
  ASSERT_EQ(parts.part_count(), 3u);
  const auto mixed = closed_for_contact(parts);
  ASSERT_TRUE(mixed);
  EXPECT_EQ(mixed->mesh.part_count(), 2u);
  EXPECT_TRUE(mixed->mesh.is_closed());
  EXPECT_EQ(mixed->repair,
            "1 of its 3 parts not closed (3 open edges): their convex hulls are used for contact; "
            "1 of its 3 parts open and flat: left out of contact");
  const auto none = closed_for_contact(flat);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().find("flat"), std::string::npos) << none.error();
}

TEST(TriangleMesh, PartsKeepTheirOwnVerticesThroughTransforms) {
  TriangleMesh m = make_box({0.02f, 0.02f, 0.02f});
  m.append_parts(make_box({0.02f, 0.02f, 0.02f}).transformed(Eigen::Isometry3f(Eigen::Translation3f(0.02f, 0, 0))));
  EXPECT_EQ(m.part_count(), 2u);
  EXPECT_EQ(m.vertices.size(), 16u);  // the touching faces' corners are not shared
  EXPECT_TRUE(m.is_closed());
  const TriangleMesh moved = m.scaled(2).centred();
  ASSERT_EQ(moved.part_count(), 2u);
  EXPECT_EQ(moved.part(1).triangles.size(), 12u);
  EXPECT_NEAR(moved.part(1).volume(), 8 * 0.02 * 0.02 * 0.02, 1e-9);
  EXPECT_NEAR(moved.part(1).bounds().min().x(), 0.0f, 1e-6f);
}

}  // namespace
}  // namespace graspd::sim
