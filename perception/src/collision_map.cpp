#include "graspd/perception/collision_map.hpp"

#include <cmath>
#include <sstream>

#include <octomap/OcTree.h>

namespace graspd::perception {

std::unique_ptr<octomap::OcTree> build_collision_map(const cv::Mat1f& depth, const PinholeCamera& camera,
                                                     const Eigen::Isometry3d& T_base_camera,
                                                     double resolution, int stride) {
  auto tree = std::make_unique<octomap::OcTree>(resolution);
  octomap::KeySet occupied;
  const Eigen::Matrix3f R = T_base_camera.linear().cast<float>();
  const Eigen::Vector3f t = T_base_camera.translation().cast<float>();
  octomap::OcTreeKey previous;
  bool have_previous = false;
  for (int v = 0; v < depth.rows; v += stride) {
    const float* row = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; u += stride) {
      const float z = row[u];
      if (std::isnan(z)) continue;
      const Eigen::Vector3f p_camera(static_cast<float>((u - camera.cx) / camera.fx) * z,
                                     static_cast<float>((v - camera.cy) / camera.fy) * z, z);
      const Eigen::Vector3f p = R * p_camera + t;
      octomap::OcTreeKey key;
      if (!tree->coordToKeyChecked(p.x(), p.y(), p.z(), key)) continue;
      // Neighbouring pixels mostly fall in one voxel (1 cm is ~8 pixels at 0.6 m): skip the
      // repeats before the hash set sees them.
      if (have_previous && key == previous) continue;
      occupied.insert(key);
      previous = key;
      have_previous = true;
    }
  }
  // Each key once, into an empty tree: set it to a hit's log-odds, as updateNode would, without the
  // search updateNode makes first for a node already at its clamp (a fifth of the build).
  const float hit = tree->getProbHitLog();
  for (const auto& key : occupied) tree->setNodeValue(key, hit, true);
  tree->updateInnerOccupancy();
  return tree;
}

std::vector<uint8_t> serialize_octree(const octomap::OcTree& tree) {
  std::ostringstream s(std::ios::binary);
  tree.writeBinaryData(s);  // data only: the resolution travels in CollisionMap.resolution
  const std::string bytes = s.str();
  return std::vector<uint8_t>(bytes.begin(), bytes.end());
}

}  // namespace graspd::perception
