// The OctoMap perception builds from a depth frame, in the base frame, and its wire bytes
// (perception/collision_map.hpp). The planner reads the bytes with OcTree::readBinaryData (as
// planner::read_collision_map does; the planner library is not linked into this test).
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "graspd/perception/collision_map.hpp"

namespace graspd::perception {
namespace {

constexpr double kResolution = 0.02;
constexpr float kDepth = 0.6f;

PinholeCamera camera() {
  const double k[9] = {50, 0, 32, 0, 50, 24, 0, 0, 1};
  return PinholeCamera::from_k(64, 48, k);
}

/// A camera 1.01 m above the table looking straight down (x_cam = x_base, z_cam = -z_base).
/// Offsets of 1 mm keep every point 1 mm or more from a voxel boundary (plane at z = 0.41, a
/// voxel centre; x and y at 0.301 + 0.012 k, never a multiple of 0.02).
Eigen::Isometry3d looking_down() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  T.translation() = Eigen::Vector3d(0.301, -0.201, 1.01);
  return T;
}

/// The base-frame points of every stride-th pixel of a constant-depth image, computed here.
std::vector<Eigen::Vector3d> expected_points(int stride) {
  const PinholeCamera c = camera();
  const Eigen::Isometry3d T = looking_down();
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < c.height; v += stride)
    for (int u = 0; u < c.width; u += stride) points.push_back(T * c.deproject(u, v, kDepth));
  return points;
}

bool occupied(const octomap::OcTree& tree, const Eigen::Vector3d& p) {
  const octomap::OcTreeNode* node = tree.search(p.x(), p.y(), p.z());
  return node != nullptr && tree.isNodeOccupied(node);
}

size_t distinct_voxels(const octomap::OcTree& tree, const std::vector<Eigen::Vector3d>& points) {
  octomap::KeySet keys;
  for (const auto& p : points) keys.insert(tree.coordToKey(p.x(), p.y(), p.z()));
  return keys.size();
}

// Every observed pixel's base-frame point is occupied, and nothing else is.
TEST(CollisionMap, PlaneLandsAtTransformedPositions) {
  const cv::Mat1f depth(48, 64, kDepth);
  const auto tree = build_collision_map(depth, camera(), looking_down(), kResolution, 1);
  ASSERT_NE(tree, nullptr);
  EXPECT_DOUBLE_EQ(tree->getResolution(), kResolution);

  const auto points = expected_points(1);
  for (const auto& p : points) {
    ASSERT_NEAR(p.z(), 0.41, 1e-6);
    EXPECT_TRUE(occupied(*tree, p)) << p.transpose();
  }
  EXPECT_EQ(tree->getNumLeafNodes(), distinct_voxels(*tree, points));

  // Pixel (0, 0): 32 px left and 24 px up of the principal point at 0.6 m = 0.384 m and 0.288 m;
  // the camera's y (down in the image) is base -y, so up in the image is base +y.
  EXPECT_TRUE(occupied(*tree, Eigen::Vector3d(0.301 - 0.384, -0.201 + 0.288, 0.41)));
  // The camera itself, the space above the plane and below it are not occupied.
  EXPECT_FALSE(occupied(*tree, Eigen::Vector3d(0.301, -0.201, 1.01)));
  EXPECT_FALSE(occupied(*tree, Eigen::Vector3d(0.301, -0.201, 0.45)));
  EXPECT_FALSE(occupied(*tree, Eigen::Vector3d(0.301, -0.201, 0.37)));
  // The points are in the base frame, not the camera frame (where the plane is at z = 0.6).
  EXPECT_FALSE(occupied(*tree, Eigen::Vector3d(0.0, 0.0, 0.6)));
}

// stride n uses every n-th pixel in u and v only.
TEST(CollisionMap, StrideSkipsPixels) {
  const cv::Mat1f depth(48, 64, kDepth);
  const auto dense = build_collision_map(depth, camera(), looking_down(), kResolution, 1);
  const auto sparse = build_collision_map(depth, camera(), looking_down(), kResolution, 4);
  const auto points = expected_points(4);
  for (const auto& p : points) EXPECT_TRUE(occupied(*sparse, p)) << p.transpose();
  EXPECT_EQ(sparse->getNumLeafNodes(), distinct_voxels(*sparse, points));
  EXPECT_LT(sparse->getNumLeafNodes(), dense->getNumLeafNodes());
}

// Pixels without a reading (NaN) add nothing.
TEST(CollisionMap, NaNPixelsAreSkipped) {
  cv::Mat1f depth(48, 64, std::numeric_limits<float>::quiet_NaN());
  const auto empty = build_collision_map(depth, camera(), looking_down(), kResolution, 1);
  EXPECT_EQ(empty->getNumLeafNodes(), 0u);
  depth(24, 32) = kDepth;  // the principal point: straight below the camera
  const auto one = build_collision_map(depth, camera(), looking_down(), kResolution, 1);
  EXPECT_EQ(one->getNumLeafNodes(), 1u);
  EXPECT_TRUE(occupied(*one, Eigen::Vector3d(0.301, -0.201, 0.41)));
}

// The bytes on the wire read back to the same map.
TEST(CollisionMap, SerializedBytesReadBack) {
  const cv::Mat1f depth(48, 64, kDepth);
  const auto tree = build_collision_map(depth, camera(), looking_down(), kResolution, 2);
  const std::vector<uint8_t> bytes = serialize_octree(*tree);
  ASSERT_FALSE(bytes.empty());

  std::istringstream in(std::string(bytes.begin(), bytes.end()), std::ios::binary);
  octomap::OcTree back(kResolution);
  ASSERT_TRUE(back.readBinaryData(in));
  EXPECT_EQ(back.getNumLeafNodes(), tree->getNumLeafNodes());
  EXPECT_GT(back.getNumLeafNodes(), 0u);
  for (const auto& p : expected_points(2)) EXPECT_TRUE(occupied(back, p)) << p.transpose();
  EXPECT_FALSE(occupied(back, Eigen::Vector3d(0.301, -0.201, 0.45)));
}

}  // namespace
}  // namespace graspd::perception
