// The map kept over frames: ray-cast insertion (free, occupied, unknown), what a later frame
// clears, and the bounds a stream's map keeps.
#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "graspd/common/geometry.hpp"
#include "graspd/planner/grasp_checker.hpp"
#include "graspd/planner/scene.hpp"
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

// The border of unseen space: unknown voxels each beside a free one, around the frustum the camera
// saw through and beyond the workspace box; nothing inside seen space, nothing behind a surface
// where only occupied voxels face it.
TEST(SceneMap, TheBorderOfUnseenSpaceIsTheUnknownVoxelsThatFaceFreeOnes) {
  SceneConfig config;
  config.workspace_max = {3.0, 3.0, 0.5};  // the camera's rays leave the box at its top
  SceneMap map(kRes, config);
  EXPECT_TRUE(map.unseen_border({0, -0.5, -0.2}, {1, 0.5, 0.7}).empty()) << "nothing seen: no border";
  ASSERT_TRUE(map.insert(table_scan(0.1), kCamera));
  const std::vector<Eigen::Vector3d> border = map.unseen_border({0, -0.5, -0.2}, {1, 0.5, 0.7});
  ASSERT_GT(border.size(), 1000u);
  const double r = kRes;
  size_t at_box_top = 0;
  for (const Eigen::Vector3d& p : border) {
    ASSERT_EQ(map.at(p), Knowledge::Unknown) << p.transpose();
    bool faces_free = false;
    for (int axis = 0; axis < 3; ++axis) {
      for (double step : {-r, r}) {
        Eigen::Vector3d n = p;
        n[axis] += step;
        faces_free = faces_free || map.at(n) == Knowledge::Free;
      }
    }
    ASSERT_TRUE(faces_free) << p.transpose();
    ASSERT_GE(p.x(), -r);
    ASSERT_LE(p.z(), 0.7 + r);
    if (p.z() > 0.5) ++at_box_top;
  }
  EXPECT_GT(at_box_top, 0u) << "beyond the workspace box is unseen too";
  // The frustum's side: beside seen space at the height of the box.
  const auto near = [&](const Eigen::Vector3d& q) {
    return std::any_of(border.begin(), border.end(), [&](const Eigen::Vector3d& p) { return (p - q).norm() < 0.03; });
  };
  EXPECT_TRUE(near({0.5, 0.16, 0.05})) << "the side of what the camera saw";
  EXPECT_FALSE(near({0.5, 0.0, -0.05})) << "under the table: behind its occupied top, no free voxel beside it";
  EXPECT_FALSE(near({0.47, 0.05, 0.3})) << "seen free";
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

namespace graspd::planner {
namespace {

/// What perception builds of a frame: its occupied voxels only.
octomap::OcTree occupied_only(const std::vector<Eigen::Vector3f>& points) {
  octomap::OcTree tree(kRes);
  for (const auto& p : points) tree.updateNode(p.x(), p.y(), p.z(), true, true);
  tree.updateInnerOccupancy();
  return tree;
}

Eigen::Isometry3d camera_at(const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p;
  return T;
}

bool occupied(const octomap::OcTree& map, double x, double y, double z) {
  const auto* n = map.search(x, y, z);
  return n && map.isNodeOccupied(n);
}

// perception.map frame: every frame is planned against its own map. kept: a stream's frames go
// into its map, which keeps what an earlier frame saw; frames without a stream get their own.
TEST(Scene, KeptStreamsRememberWhatEarlierFramesSawFramesAndUnnamedStreamsDoNot) {
  auto with_box = occupied_only(table_scan(0.1));
  // The second frame looks at the table beside the box only.
  std::vector<Eigen::Vector3f> beside;
  for (const auto& p : table_scan(0.0))
    if (p.x() < 0.45) beside.push_back(p);
  auto without = occupied_only(beside);

  PerceptionConfig frame_mode;
  Scene frames(frame_mode, SceneConfig{});
  EXPECT_EQ(frames.update("cam", with_box, camera_at(kCamera), 1.0).map, &with_box);
  const SceneUse f2 = frames.update("cam", without, camera_at(kCamera), 2.0);
  EXPECT_FALSE(f2.kept);
  EXPECT_FALSE(occupied(*f2.map, 0.5, 0.0, 0.102));

  PerceptionConfig kept_mode;
  kept_mode.map = "kept";
  Scene kept(kept_mode, SceneConfig{});
  const SceneUse k1 = kept.update("cam", with_box, camera_at(kCamera), 1.0);
  EXPECT_TRUE(k1.kept);
  EXPECT_TRUE(k1.note.empty()) << k1.note;
  const SceneUse k2 = kept.update("cam", without, camera_at(kCamera), 2.0);
  ASSERT_TRUE(k2.kept) << k2.note;
  EXPECT_EQ(k2.frames, 2u);
  EXPECT_TRUE(occupied(*k2.map, 0.5, 0.0, 0.102)) << "the box the first frame saw";
  EXPECT_TRUE(occupied(*k2.map, 0.4, 0.0, 0.002));
  ASSERT_NE(kept.map("cam"), nullptr);
  EXPECT_EQ(kept.map("cam")->at({0.5, 0.0, 0.3}), Knowledge::Free);

  EXPECT_FALSE(kept.update("", without, camera_at(kCamera), 3.0).kept) << "no stream: its own map";
  EXPECT_EQ(kept.update("other", without, camera_at(kCamera), 3.0).frames, 1u) << "another stream's map is its own";
  kept.clear("cam");
  EXPECT_EQ(kept.map("cam"), nullptr);
  EXPECT_EQ(kept.update("cam", without, camera_at(kCamera), 4.0).frames, 1u) << "started afresh";
}

// A frame's map finer than the kept map (perception.octomap_resolution 5 mm, planner.scene.resolution
// 1 cm) goes in as the kept map's voxels: the kept map is the one a 1 cm frame of the same readings
// makes, leaf for leaf, and its rays are as few.
TEST(Scene, AFinerFrameMapIsFusedAsTheKeptMapsVoxels) {
  const std::vector<Eigen::Vector3f> readings = table_scan(0.1);
  octomap::OcTree fine(0.005);
  for (const auto& p : readings) fine.updateNode(p.x(), p.y(), p.z(), true, true);
  fine.updateInnerOccupancy();
  auto coarse = occupied_only(readings);
  ASSERT_GT(occupied_centres(fine).size(), 2 * occupied_centres(coarse).size());

  PerceptionConfig kept_mode;
  kept_mode.map = "kept";
  SceneConfig config;
  ASSERT_DOUBLE_EQ(config.resolution, kRes);
  Scene from_fine(kept_mode, config), from_coarse(kept_mode, config);
  ASSERT_TRUE(from_fine.update("cam", fine, camera_at(kCamera), 1.0).kept);
  ASSERT_TRUE(from_coarse.update("cam", coarse, camera_at(kCamera), 1.0).kept);
  const octomap::OcTree& a = from_fine.map("cam")->tree();
  const octomap::OcTree& b = from_coarse.map("cam")->tree();
  EXPECT_DOUBLE_EQ(a.getResolution(), kRes);
  EXPECT_EQ(a.getNumLeafNodes(), b.getNumLeafNodes());
  for (auto it = b.begin_leafs(), end = b.end_leafs(); it != end; ++it) {
    const octomap::OcTreeNode* n = a.search(it.getKey(), static_cast<unsigned>(it.getDepth()));
    ASSERT_NE(n, nullptr) << it.getCoordinate();
    EXPECT_EQ(a.isNodeOccupied(n), b.isNodeOccupied(*it)) << it.getCoordinate();
  }
}

// The arm's links are checked against a frame's 5 mm map at 1 cm: a coarse voxel is occupied
// where any fine one in it is, and nowhere else.
TEST(CoarserMap, ACoarseVoxelIsOccupiedWhereAFineOneInItIs) {
  octomap::OcTree fine(0.005);
  fine.updateNode(0.5012, 0.0031, 0.1022, true, true);  // in the 1 cm voxel [0.50, 0.51) x [0, 0.01) x [0.10, 0.11)
  fine.updateNode(0.5088, 0.0071, 0.1093, true, true);  // the same one
  fine.updateNode(0.4993, 0.0, 0.1, false, true);       // free: not carried over
  fine.updateNode(0.3, -0.2, 0.0, true, true);
  fine.updateInnerOccupancy();
  const auto coarse = coarser_map(fine, 0.01);
  EXPECT_DOUBLE_EQ(coarse->getResolution(), 0.01);
  EXPECT_EQ(coarse->getNumLeafNodes(), 2u);
  EXPECT_TRUE(occupied(*coarse, 0.505, 0.005, 0.105));
  EXPECT_TRUE(occupied(*coarse, 0.305, -0.195, 0.005));
  EXPECT_EQ(coarse->search(0.495, 0.005, 0.105), nullptr) << "the free fine voxel's coarse one";
}

// A frame older than its stream's newest, or whose camera jumped, is not fused: it is planned
// against its own map, and the note says why.
TEST(Scene, OutOfOrderFramesAndCameraJumpsAreNotFused) {
  PerceptionConfig kept_mode;
  kept_mode.map = "kept";
  Scene kept(kept_mode, SceneConfig{});
  auto frame = occupied_only(table_scan(0.1));
  ASSERT_TRUE(kept.update("cam", frame, camera_at(kCamera), 10.0).kept);
  const SceneUse late = kept.update("cam", frame, camera_at(kCamera), 9.5);
  EXPECT_FALSE(late.kept);
  EXPECT_EQ(late.map, &frame);
  EXPECT_NE(late.note.find("out of order"), std::string::npos) << late.note;
  const SceneUse jumped = kept.update("cam", frame, camera_at(kCamera + Eigen::Vector3d(0.8, 0, 0)), 11.0);
  EXPECT_FALSE(jumped.kept);
  EXPECT_NE(jumped.note.find("planner.scene.max_camera_jump"), std::string::npos) << jumped.note;
  EXPECT_EQ(kept.map("cam")->frames(), 1u);
  EXPECT_TRUE(kept.update("cam", frame, camera_at(kCamera + Eigen::Vector3d(0.05, 0, 0)), 12.0).kept)
      << "a head that turns a little is the same base";
}

}  // namespace
}  // namespace graspd::planner

namespace graspd::planner {
namespace {

// In a kept map the gripper must reach a grasp through space a frame saw free. The same top-down
// grasp of the box is refused while only a camera at the box's side has looked (the space above
// it never seen), and taken once a camera above has seen it.
TEST(GraspCheckerInAKeptMap, AnApproachThroughUnseenSpaceIsRefusedUntilThatSpaceIsSeen) {
  const GripperConfig gripper;
  PlannerConfig planner;
  planner.unseen_space = "avoid";
  const GraspChecker checker(gripper, planner);
  GraspProposal grasp;
  grasp.T_base_grasp.linear() = rotation_from_xz({1, 0, 0}, {0, 0, -1});
  grasp.T_base_grasp.translation() = Eigen::Vector3d(0.5, 0.0, 0.085);
  grasp.width = 0.04;

  SceneMap map(kRes, SceneConfig{});
  // From the side: the box's front face and the table before it.
  std::vector<Eigen::Vector3f> side;
  for (double y = -0.02; y <= 0.02; y += 0.005)
    for (double z = 0.0; z <= 0.1; z += 0.005) side.emplace_back(0.48f, static_cast<float>(y), static_cast<float>(z));
  for (double x = 0.35; x < 0.475; x += 0.005)
    for (double y = -0.1; y <= 0.1; y += 0.005) side.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0f);
  ASSERT_TRUE(map.insert(side, {0.2, 0.0, 0.12}));
  EXPECT_EQ(checker.check(map.tree(), grasp), GraspCheck::Clear) << "without the kept map, unseen counts as free";
  const SeenSpace seen{nullptr, &map};
  EXPECT_EQ(checker.check(map.tree(), grasp, &seen), GraspCheck::ApproachUnseen);

  ASSERT_TRUE(map.insert(table_scan(0.1), kCamera));  // the camera above the table
  EXPECT_EQ(checker.check(map.tree(), grasp, &seen), GraspCheck::Clear);
}

}  // namespace
}  // namespace graspd::planner
