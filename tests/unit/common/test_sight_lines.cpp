#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "graspd/common/sight_lines.hpp"

namespace graspd {
namespace {

PinholeCamera camera() {
  PinholeCamera c;
  c.width = 64;
  c.height = 48;
  c.fx = c.fy = 50;
  c.cx = 32;
  c.cy = 24;
  return c;
}

// A camera at the base's origin looking along the base's x axis (optical z = base x).
Eigen::Isometry3d looking_along_x() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return T;
}

TEST(SightLines, InFrontOfTheReadingIsSeenAndBehindItIsNot) {
  const PinholeCamera cam = camera();
  std::vector<float> depth(static_cast<size_t>(cam.width * cam.height), 1.0f);  // a wall 1 m ahead
  const SightLines sight(depth.data(), cam, looking_along_x(), 4);
  EXPECT_EQ(sight.columns(), 16);
  EXPECT_EQ(sight.rows(), 12);
  EXPECT_TRUE(sight.seen_free({0.5, 0.0, 0.0}));
  EXPECT_TRUE(sight.seen_free({0.99, 0.1, -0.1}));
  EXPECT_FALSE(sight.seen_free({1.01, 0.0, 0.0})) << "behind the wall";
  EXPECT_FALSE(sight.seen_free({-0.5, 0.0, 0.0})) << "behind the camera";
  EXPECT_FALSE(sight.seen_free({0.5, 0.5, 0.0})) << "outside the image";
}

TEST(SightLines, ABlockWithAPixelWithoutReadingSawNothingAndAFarReadingSawThrough) {
  const PinholeCamera cam = camera();
  std::vector<float> depth(static_cast<size_t>(cam.width * cam.height), 1.0f);
  depth[24 * 64 + 32] = std::numeric_limits<float>::quiet_NaN();  // the pixel on the optical axis
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 4; ++u) depth[static_cast<size_t>(v * 64 + u)] = 0.4f;  // a near corner
  for (int v = 0; v < 48; ++v) depth[static_cast<size_t>(v * 64 + 60)] = 5.0f;   // far, in a column's block
  const SightLines sight(depth.data(), cam, looking_along_x(), 4);
  EXPECT_FALSE(sight.seen_free({0.5, 0.0, 0.0})) << "its block has a pixel without reading";
  // The top-left block: its nearest reading is the corner's 0.4 m.
  const Eigen::Vector3d corner(0.3, 0.3 * 31 / 50, 0.3 * 23 / 50);  // pixel (1, 1) at 0.3 m
  EXPECT_TRUE(sight.seen_free(corner));
  EXPECT_FALSE(sight.seen_free(corner * 0.45 / 0.3)) << "behind the corner's reading";
  // A block holding a far reading and 1 m ones: the nearest, 1 m, decides.
  const Eigen::Vector3d right(1.5, -1.5 * 29 / 50, 0.0);  // pixel (61, 24) at 1.5 m
  EXPECT_FALSE(sight.seen_free(right));
  EXPECT_TRUE(sight.seen_free(right * 0.9 / 1.5));
}

// A hole in the depth (a depth camera's dropouts at an edge) takes the nearest reading within the
// fill of it (4 px: one block); a hole wider than that, and every hole without filling, saw nothing.
TEST(SightLines, AHoleTakesTheNearestReadingAroundItWithinTheFill) {
  const PinholeCamera cam = camera();
  std::vector<float> depth(static_cast<size_t>(cam.width * cam.height), 1.0f);
  for (int v = 20; v < 28; ++v)
    for (int u = 28; u < 36; ++u) depth[static_cast<size_t>(v * 64 + u)] = 0.0f;  // a hole of 2 x 2 blocks
  for (int v = 28; v < 32; ++v)
    for (int u = 28; u < 32; ++u) depth[static_cast<size_t>(v * 64 + u)] = 0.8f;  // a nearer block below it
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 16; ++u) depth[static_cast<size_t>(v * 64 + u)] = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Vector3d axis(0.75, 0.0, 0.0), axis_far(0.85, 0.0, 0.0);  // in the hole
  const Eigen::Vector3d left(0.5, 0.5 * 30 / 50, 0.0);                    // pixel (2, 24): the wide hole
  EXPECT_FALSE(SightLines(depth.data(), cam, looking_along_x(), 4).seen_free(axis)) << "not filled";

  const SightLines one(depth.data(), cam, looking_along_x(), 4, 4);
  EXPECT_TRUE(one.seen_free(axis));
  EXPECT_FALSE(one.seen_free(axis_far)) << "the nearest reading around the hole, 0.8 m, bounds it";
  EXPECT_FALSE(one.seen_free(left)) << "four blocks wide: its middle has no reading within one block";
  EXPECT_TRUE(SightLines(depth.data(), cam, looking_along_x(), 4, 16).seen_free(left));

  // Seeing through the wide holes (a camera whose wide holes are where nothing is in range): the
  // wide hole saw through, the small one is still bounded by the reading around it.
  const SightLines through(depth.data(), cam, looking_along_x(), 4, 4, true);
  EXPECT_TRUE(through.seen_free(left * 20));
  EXPECT_TRUE(through.seen_free(axis));
  EXPECT_FALSE(through.seen_free(axis_far));
}

TEST(SightLines, ComeBackFromTheirPartsAndRefuseWrongSizes) {
  const PinholeCamera cam = camera();
  std::vector<float> depth(static_cast<size_t>(cam.width * cam.height), 1.0f);
  const SightLines sight(depth.data(), cam, looking_along_x(), 4);
  const SightLines back(sight.nearest(), sight.block(), sight.camera(), sight.T_base_camera());
  EXPECT_TRUE(back.seen_free({0.5, 0.0, 0.0}));
  const SightLines in_mm(SightLines::from_mm(sight.nearest_mm()), sight.block(), sight.camera(), sight.T_base_camera());
  EXPECT_TRUE(in_mm.seen_free({0.999, 0.0, 0.0}));
  EXPECT_FALSE(in_mm.seen_free({1.0005, 0.0, 0.0}));
  const SightLines wrong(std::vector<float>(5, 1.0f), 4, cam, looking_along_x());
  EXPECT_TRUE(wrong.empty());
  EXPECT_FALSE(wrong.seen_free({0.5, 0.0, 0.0}));
}

}  // namespace
}  // namespace graspd
