// The map kept over frames: ray-cast insertion (free, occupied, unknown), what a later frame
// clears, and the bounds a stream's map keeps.
#include <filesystem>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "graspd/planner/scene_map.hpp"
#include "graspd/testing/scratch_dir.hpp"

namespace graspd::planner {
namespace {

constexpr double kRes = 0.01;
const Eigen::Vector3d kCamera(0.5, 0.0, 0.6);  // above the table, looking down

/// A table top (z = 0) over [0.35, 0.65] x [-0.15, 0.15] sampled every 5 mm as a camera above it
/// sees it, with a 4 x 4 cm box of height `box_height` at (0.5, 0) (0: no box).
std::vector<Eigen::Vector3f> table_scan(double box_height) {
  std::vector<Eigen::Vector3f> points;
  for (double x = 0.35; x <= 0.65; x += 0.005) {
    for (double y = -0.15; y <= 0.15; y += 0.005) {
      const bool on_box = box_height > 0 && std::abs(x - 0.5) < 0.02 && std::abs(y) < 0.02;
      points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(on_box ? box_height : 0.0));
    }
  }
  return points;
}

// Space between the camera and what it saw is free, the surfaces occupied, what lies behind them
// unknown.
TEST(SceneMap, ASeenTableIsOccupiedFreeAboveUnknownBelow) {
  SceneMap map(kRes, SceneConfig{});
  EXPECT_EQ(map.at({0.5, 0.0, 0.3}), Knowledge::Unknown) << "nothing seen yet";
  const auto fused = map.insert(table_scan(0.1), kCamera);
  ASSERT_TRUE(fused) << fused.error();
  EXPECT_GT(fused->free, fused->occupied);
  EXPECT_EQ(map.at({0.45, 0.1, 0.002}), Knowledge::Occupied);
  EXPECT_EQ(map.at({0.5, 0.0, 0.102}), Knowledge::Occupied) << "the box's top";
  EXPECT_EQ(map.at({0.47, 0.05, 0.3}), Knowledge::Free);
  EXPECT_EQ(map.at({0.5, 0.0, 0.05}), Knowledge::Unknown) << "inside the box: behind its top";
  EXPECT_EQ(map.at({0.45, 0.1, -0.05}), Knowledge::Unknown) << "under the table";
  EXPECT_EQ(map.at({1.5, 0.0, 0.3}), Knowledge::Unknown) << "never looked at";
  EXPECT_EQ(map.frames(), 1u);
}

// A box taken away is cleared by the next frame whose rays pass through where it was; the table
// stays. Then the map is cleared and all is unknown again.
TEST(SceneMap, ARemovedBoxIsClearedByTheNextFrameThatSeesThroughItsPlace) {
  SceneMap map(kRes, SceneConfig{});
  ASSERT_TRUE(map.insert(table_scan(0.1), kCamera));
  ASSERT_EQ(map.at({0.5, 0.0, 0.102}), Knowledge::Occupied);
  ASSERT_TRUE(map.insert(table_scan(0.0), kCamera));
  EXPECT_EQ(map.at({0.5, 0.0, 0.102}), Knowledge::Free) << "seen through in the second frame";
  EXPECT_EQ(map.at({0.5, 0.0, 0.002}), Knowledge::Occupied) << "the table where the box stood";
  EXPECT_EQ(map.at({0.45, 0.1, 0.002}), Knowledge::Occupied);
  EXPECT_EQ(map.frames(), 2u);
  map.clear();
  EXPECT_EQ(map.at({0.45, 0.1, 0.002}), Knowledge::Unknown);
  EXPECT_EQ(map.frames(), 0u);
}

// A frame from another side fills in what the first one could not see, and keeps what it saw.
TEST(SceneMap, ASecondViewKeepsTheFirstAndAddsWhatItSees) {
  SceneMap map(kRes, SceneConfig{});
  ASSERT_TRUE(map.insert(table_scan(0.0), kCamera));
  // A wall at x = 0.8 seen from the side, beyond the first view.
  std::vector<Eigen::Vector3f> wall;
  for (double y = -0.1; y <= 0.1; y += 0.005)
    for (double z = 0.0; z <= 0.3; z += 0.005) wall.emplace_back(0.8f, static_cast<float>(y), static_cast<float>(z));
  EXPECT_EQ(map.at({0.8, 0.0, 0.15}), Knowledge::Unknown);
  ASSERT_TRUE(map.insert(wall, {0.3, 0.0, 0.15}));
  EXPECT_EQ(map.at({0.805, 0.0, 0.155}), Knowledge::Occupied);
  EXPECT_EQ(map.at({0.6, 0.0, 0.15}), Knowledge::Free);
  EXPECT_EQ(map.at({0.45, 0.1, 0.002}), Knowledge::Occupied) << "the first view's table is still there";
}

// Rays end at the workspace box and at max_range; a frame that could grow the map past its voxel
// limit is refused with the reason, and the map is left as it was.
TEST(SceneMap, TheMapKeepsToItsBoxItsRangeAndItsVoxelLimit) {
  SceneConfig boxed;
  boxed.workspace_min = {0.0, -1.0, -0.1};
  boxed.workspace_max = {1.0, 1.0, 0.2};  // the camera at z = 0.6 is outside: its rays are cut
  SceneMap map(kRes, boxed);
  ASSERT_TRUE(map.insert(table_scan(0.0), kCamera));
  EXPECT_EQ(map.at({0.45, 0.1, 0.002}), Knowledge::Occupied);
  EXPECT_EQ(map.at({0.45, 0.1, 0.1}), Knowledge::Free);
  EXPECT_EQ(map.at({0.45, 0.1, 0.3}), Knowledge::Unknown) << "above the box: not kept";

  SceneConfig near;
  near.max_range = 0.3;  // the table is 0.6 m from the camera
  SceneMap short_range(kRes, near);
  ASSERT_TRUE(short_range.insert(table_scan(0.0), kCamera));
  // A reading beyond the range is not used at all: neither its end nor its ray.
  EXPECT_EQ(short_range.at({0.45, 0.1, 0.002}), Knowledge::Unknown);
  EXPECT_EQ(short_range.at({0.5, 0.0, 0.45}), Knowledge::Unknown);
  EXPECT_EQ(short_range.voxels(), 0u);

  SceneConfig small;
  small.max_voxels = 1000;
  SceneMap limited(kRes, small);
  const auto refused = limited.insert(table_scan(0.1), kCamera);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().find("planner.scene.max_voxels (1000)"), std::string::npos) << refused.error();
  EXPECT_EQ(limited.voxels(), 0u);
  EXPECT_EQ(limited.frames(), 0u);
}

// A saved map is OctoMap's own .bt, with free and occupied space as the map holds them.
TEST(SceneMap, ASavedMapIsAnOctoMapFileWithFreeAndOccupiedSpace) {
  SceneMap map(kRes, SceneConfig{});
  ASSERT_TRUE(map.insert(table_scan(0.1), kCamera));
  const auto path = (testing::scratch_dir() / "scene.bt").string();
  ASSERT_TRUE(map.write(path));
  octomap::OcTree read(kRes);
  ASSERT_TRUE(read.readBinary(path));
  const auto* box = read.search(0.5, 0.0, 0.102);
  const auto* air = read.search(0.47, 0.05, 0.3);
  ASSERT_TRUE(box && air);
  EXPECT_TRUE(read.isNodeOccupied(box));
  EXPECT_FALSE(read.isNodeOccupied(air));
  EXPECT_FALSE(map.write("/nonexistent/folder/scene.bt"));
}

// The rays of a frame whose map perception built end in its occupied voxels.
TEST(SceneMap, OccupiedCentresAreTheVoxelsOfAnOccupiedOnlyMap) {
  octomap::OcTree tree(kRes);
  tree.updateNode(0.505, 0.005, 0.005, true);
  tree.updateNode(0.305, 0.005, 0.005, false);
  const auto centres = occupied_centres(tree);
  ASSERT_EQ(centres.size(), 1u);
  EXPECT_NEAR(centres[0].x(), 0.505, 1e-6);
}

}  // namespace
}  // namespace graspd::planner
