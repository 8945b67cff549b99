// Antipodal grasp sampling with robust force closure (datagen/include/graspd/datagen/antipodal.hpp).

#include "graspd/datagen/antipodal.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace graspd::datagen {
namespace {

const GripperConfig kGripper;  // 8 cm opening

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / 3.14159265358979323846;
}

TEST(ForceClosure, NeedsTheLineInsideBothFrictionCones) {
  const Eigen::Vector3d c0(-0.02, 0, 0), c1(0.02, 0, 0), out0(-1, 0, 0), out1(1, 0, 0);
  EXPECT_TRUE(in_force_closure(c0, out0, c1, out1, 0.5));
  // Faces tilted by 20 deg: inside a 26.6 deg cone (mu 0.5), outside a 16.7 deg one (mu 0.3).
  const Eigen::Vector3d tilted(-std::cos(20 * 3.14159265358979323846 / 180), std::sin(20 * 3.14159265358979323846 / 180), 0);
  EXPECT_TRUE(in_force_closure(c0, tilted, c1, out1, 0.5));
  EXPECT_FALSE(in_force_closure(c0, tilted, c1, out1, 0.3));
  // Normals pointing the wrong way (the line leaves the object at a contact) never hold.
  EXPECT_FALSE(in_force_closure(c0, out1, c1, out1, 0.9));
  EXPECT_FALSE(in_force_closure(c0, out0, c0, out1, 0.9));  // one point is no grasp
}

TEST(AntipodalSampler, GraspsABoxAcrossItsFacePairsThatFitTheGripper) {
  // 4 x 6 x 12 cm: only the 4 and 6 cm spans fit the 8 cm opening.
  const sim::TriangleMesh box = sim::make_box(Eigen::Vector3f(0.04f, 0.06f, 0.12f));
  AntipodalConfig cfg;
  cfg.max_grasps = 40;
  const auto grasps = sample_antipodal_grasps(box, kGripper, cfg, 7);
  ASSERT_GE(grasps.size(), 20u);
  const double cone_deg = std::atan(cfg.friction) * 180 / 3.14159265358979323846;
  for (const auto& g : grasps) {
    EXPECT_GE(g.quality, cfg.min_quality);
    EXPECT_LE(g.quality, 1.0);
    EXPECT_LE(g.width, kGripper.max_opening);
    // Across x (4 cm) or y (6 cm), never along z; contacts on the two opposite faces.
    const bool across_x = std::abs(g.axis.x()) > std::abs(g.axis.y());
    EXPECT_LT(std::abs(g.axis.z()), std::sin(cone_deg * 3.14159265358979323846 / 180) + 1e-6);
    const int a = across_x ? 0 : 1;
    const double half = across_x ? 0.02 : 0.03;
    EXPECT_NEAR(std::abs(g.contacts[0][a]), half, 1e-5);
    EXPECT_NEAR(std::abs(g.contacts[1][a]), half, 1e-5);
    EXPECT_LT(g.contacts[0][a] * g.contacts[1][a], 0);
    EXPECT_NEAR(g.width, (g.contacts[1] - g.contacts[0]).dot(g.axis), 1e-9);
    EXPECT_LE(angle_deg(g.axis, -g.normals[0]), cone_deg + 1e-6);
    EXPECT_LE(angle_deg(-g.axis, -g.normals[1]), cone_deg + 1e-6);
  }
  for (std::size_t i = 1; i < grasps.size(); ++i) EXPECT_GE(grasps[i - 1].quality, grasps[i].quality);
}

TEST(AntipodalSampler, SphereGraspsPassNearTheCentreAndRobustOnesNearer) {
  const sim::TriangleMesh sphere = sim::make_ellipsoid(Eigen::Vector3f::Constant(0.03f), 24, 32);
  AntipodalConfig cfg;
  cfg.max_grasps = 30;
  const auto grasps = sample_antipodal_grasps(sphere, kGripper, cfg, 3);
  ASSERT_GE(grasps.size(), 20u);
  for (const auto& g : grasps) {
    // A chord inside both friction cones passes within R sin(atan mu) of the centre.
    const double off_centre = g.contacts[0].cross(g.axis).norm();
    EXPECT_LT(off_centre, 0.03 * std::sin(std::atan(cfg.friction)) + 1e-3);
    EXPECT_NEAR(g.width, 0.06, 0.03 * (1 - std::cos(std::atan(cfg.friction))) * 2 + 1e-3);
  }
  // A stricter robustness threshold keeps grasps that are, on average, more central.
  AntipodalConfig strict = cfg;
  strict.min_quality = 0.95;
  const auto robust = sample_antipodal_grasps(sphere, kGripper, strict, 3);
  ASSERT_FALSE(robust.empty());
  const auto mean_offset = [](const std::vector<AntipodalGrasp>& gs) {
    double sum = 0;
    for (const auto& g : gs) sum += g.contacts[0].cross(g.axis).norm();
    return sum / static_cast<double>(gs.size());
  };
  EXPECT_LT(mean_offset(robust), mean_offset(grasps));
}

TEST(AntipodalSampler, ObjectsWiderThanTheGripperOrFrictionlessGetNone) {
  const sim::TriangleMesh wide = sim::make_box(Eigen::Vector3f::Constant(0.10f));
  EXPECT_TRUE(sample_antipodal_grasps(wide, kGripper, AntipodalConfig{}, 1).empty());
  AntipodalConfig slippery;
  slippery.friction = 0.02;  // a 1.1 deg cone: the perturbed lines leave it
  const sim::TriangleMesh sphere = sim::make_ellipsoid(Eigen::Vector3f::Constant(0.03f), 24, 32);
  EXPECT_TRUE(sample_antipodal_grasps(sphere, kGripper, slippery, 1).empty());
}

TEST(AntipodalSampler, TheSameSeedGivesTheSameGrasps) {
  const sim::TriangleMesh cylinder = sim::make_cylinder(0.025f, 0.1f);
  AntipodalConfig cfg;
  cfg.max_grasps = 25;
  const auto a = sample_antipodal_grasps(cylinder, kGripper, cfg, 11);
  const auto b = sample_antipodal_grasps(cylinder, kGripper, cfg, 11);
  const auto c = sample_antipodal_grasps(cylinder, kGripper, cfg, 12);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].contacts[0], b[i].contacts[0]);
    EXPECT_EQ(a[i].contacts[1], b[i].contacts[1]);
    EXPECT_EQ(a[i].quality, b[i].quality);
  }
  EXPECT_NE(a.front().contacts[0], c.front().contacts[0]);
  // Kept grasps are distinct.
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j)
      EXPECT_GE(std::min(std::max((a[i].contacts[0] - a[j].contacts[0]).norm(), (a[i].contacts[1] - a[j].contacts[1]).norm()),
                         std::max((a[i].contacts[0] - a[j].contacts[1]).norm(), (a[i].contacts[1] - a[j].contacts[0]).norm())),
                cfg.min_separation);
}

TEST(AntipodalSampler, BadConfigurationsAndEmptyMeshesAreRefused) {
  AntipodalConfig cfg;
  EXPECT_TRUE(cfg.validate().empty());
  cfg.friction = 0;
  EXPECT_FALSE(cfg.validate().empty());
  const sim::TriangleMesh box = sim::make_box(Eigen::Vector3f::Constant(0.05f));
  EXPECT_THROW(sample_antipodal_grasps(box, kGripper, cfg, 1), std::invalid_argument);
  EXPECT_THROW(sample_antipodal_grasps(sim::TriangleMesh{}, kGripper, AntipodalConfig{}, 1), std::invalid_argument);
  AntipodalConfig quality;
  quality.min_quality = 1.5;
  EXPECT_FALSE(quality.validate().empty());
}

}  // namespace
}  // namespace graspd::datagen
