#include "graspd/planner/scene_map.hpp"

#include <chrono>
#include <cmath>
#include <fstream>

#include <fmt/format.h>
#include <octomap/OcTree.h>

namespace graspd::planner {
namespace {

// The sensor model of "the newest frame that sees a voxel decides it" (scene_map.hpp): with
// OctoMap's clamping at 0.12 and 0.97, one hit (0.97) lifts a voxel from the lower clamp above 0.5,
// and one miss (0.02) takes it from the upper clamp below 0.5.
constexpr double kProbHit = 0.97;
constexpr double kProbMiss = 0.02;
constexpr double kClampMin = 0.12;
constexpr double kClampMax = 0.97;

octomap::point3d to_point(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

}  // namespace

const char* to_string(Knowledge k) {
  switch (k) {
    case Knowledge::Unknown: return "unknown";
    case Knowledge::Free: return "free";
    case Knowledge::Occupied: return "occupied";
  }
  return "?";
}

SceneMap::SceneMap(double resolution, const SceneConfig& config)
    : config_(config), tree_(std::make_unique<octomap::OcTree>(resolution)) {
  clear();
}

SceneMap::~SceneMap() = default;
SceneMap::SceneMap(SceneMap&&) noexcept = default;
SceneMap& SceneMap::operator=(SceneMap&&) noexcept = default;

void SceneMap::clear() {
  tree_->clear();
  tree_->setProbHit(kProbHit);
  tree_->setProbMiss(kProbMiss);
  tree_->setClampingThresMin(kClampMin);
  tree_->setClampingThresMax(kClampMax);
  octomap::point3d lo(static_cast<float>(config_.workspace_min[0]), static_cast<float>(config_.workspace_min[1]),
                      static_cast<float>(config_.workspace_min[2]));
  octomap::point3d hi(static_cast<float>(config_.workspace_max[0]), static_cast<float>(config_.workspace_max[1]),
                      static_cast<float>(config_.workspace_max[2]));
  tree_->setBBXMin(lo);
  tree_->setBBXMax(hi);
  tree_->useBBXLimit(true);
  frames_ = 0;
}

tl::expected<FrameFusion, std::string> SceneMap::insert(const std::vector<Eigen::Vector3f>& points,
                                                        const Eigen::Vector3d& origin) {
  const auto start = std::chrono::steady_clock::now();
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  for (const auto& p : points) cloud.push_back(p.x(), p.y(), p.z());
  octomap::KeySet free_cells, occupied_cells;
  // One ray per endpoint voxel: a 640x480 frame has a few ten thousand, not 300 000.
  tree_->computeDiscreteUpdate(cloud, to_point(origin), free_cells, occupied_cells, config_.max_range);
  // Each new key can add at most one leaf; pruning only takes leaves away.
  const size_t could_hold = tree_->getNumLeafNodes() + free_cells.size() + occupied_cells.size();
  if (could_hold > static_cast<size_t>(config_.max_voxels)) {
    return tl::unexpected(fmt::format(
        "the frame was not added to the map: the map holds {} voxels and this frame could add {} more, past "
        "planner.scene.max_voxels ({}); clear the map, shrink planner.scene.workspace_min/max or raise the limit",
        tree_->getNumLeafNodes(), free_cells.size() + occupied_cells.size(), config_.max_voxels));
  }
  for (const auto& key : free_cells) tree_->updateNode(key, false, true);
  for (const auto& key : occupied_cells) tree_->updateNode(key, true, true);
  tree_->updateInnerOccupancy();
  tree_->prune();
  ++frames_;
  FrameFusion out;
  out.occupied = occupied_cells.size();
  out.free = free_cells.size();
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

Knowledge SceneMap::at(const Eigen::Vector3d& p) const {
  octomap::OcTreeKey key;
  if (!tree_->inBBX(to_point(p)) || !tree_->coordToKeyChecked(to_point(p), key)) return Knowledge::Unknown;
  const octomap::OcTreeNode* node = tree_->search(key);
  if (!node) return Knowledge::Unknown;
  return tree_->isNodeOccupied(node) ? Knowledge::Occupied : Knowledge::Free;
}

size_t SceneMap::voxels() const { return tree_->getNumLeafNodes(); }

tl::expected<void, std::string> SceneMap::write(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) return tl::unexpected("cannot write '" + path + "'");
  if (!tree_->writeBinaryConst(out) || !out.flush()) return tl::unexpected("writing '" + path + "' failed");
  return {};
}

std::vector<Eigen::Vector3f> occupied_centres(const octomap::OcTree& map) {
  std::vector<Eigen::Vector3f> out;
  const double res = map.getResolution();
  for (auto it = map.begin_leafs(), end = map.end_leafs(); it != end; ++it) {
    if (!map.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    if (size <= res * 1.5) {
      out.emplace_back(it.getX(), it.getY(), it.getZ());
      continue;
    }
    const int n = static_cast<int>(std::lround(size / res));
    const double first = -size / 2 + res / 2;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          out.emplace_back(static_cast<float>(it.getX() + first + i * res), static_cast<float>(it.getY() + first + j * res),
                           static_cast<float>(it.getZ() + first + k * res));
  }
  return out;
}

}  // namespace graspd::planner
