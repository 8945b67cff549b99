#pragma once
/// @file
/// The OctoMap of what the camera saw, in the base frame, for the planner's collision checks.

#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "graspd/common/geometry.hpp"

namespace octomap {
class OcTree;
}

namespace graspd::perception {

/// Marks the voxel of every `stride`-th valid pixel occupied (endpoints only: the planner asks
/// about occupied space, and skipping free-space ray casting keeps this in milliseconds).
std::unique_ptr<octomap::OcTree> build_collision_map(const cv::Mat1f& depth, const PinholeCamera& camera,
                                                     const Eigen::Isometry3d& T_base_camera,
                                                     double resolution, int stride);

/// The tree's binary data (OcTree::writeBinaryData; no header, so the reader needs the resolution).
std::vector<uint8_t> serialize_octree(const octomap::OcTree& tree);

}  // namespace graspd::perception
