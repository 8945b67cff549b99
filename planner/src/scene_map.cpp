#include "graspd/planner/scene_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <octomap/OcTree.h>

namespace graspd::planner {
namespace internal {

/// A set of keys within one box of the key grid, as a bit per voxel: a frame's rays mark tens of
/// thousands of voxels many times over, and a hash set spent half the update on inserting them.
class KeyGrid {
 public:
  /// The box [lo, hi] of keys; false when it would take more than `max_cells` bits.
  bool reset(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi, size_t max_cells) {
    for (int i = 0; i < 3; ++i) {
      lo_[i] = lo[i];
      size_[i] = static_cast<size_t>(hi[i] - lo[i]) + 1;
    }
    const size_t cells = size_[0] * size_[1] * size_[2];
    if (cells > max_cells) return false;
    bits_.assign((cells + 63) / 64, 0);
    return true;
  }
  /// Whether k is in the box.
  bool holds(const octomap::OcTreeKey& k) const {
    for (int i = 0; i < 3; ++i) {
      if (k[i] < lo_[i] || static_cast<size_t>(k[i] - lo_[i]) >= size_[i]) return false;
    }
    return true;
  }
  void insert(const octomap::OcTreeKey& k) {
    const size_t i = index(k);
    bits_[i / 64] |= uint64_t{1} << (i % 64);
  }
  bool contains(const octomap::OcTreeKey& k) const {
    const size_t i = index(k);
    return (bits_[i / 64] >> (i % 64)) & 1;
  }
  void erase(const octomap::OcTreeKey& k) {
    const size_t i = index(k);
    bits_[i / 64] &= ~(uint64_t{1} << (i % 64));
  }
  /// Calls fn(key) for every key in the set.
  template <class Fn>
  void each(Fn&& fn) const {
    for (size_t w = 0; w < bits_.size(); ++w) {
      for (uint64_t word = bits_[w]; word; word &= word - 1) {
        size_t i = w * 64 + static_cast<size_t>(__builtin_ctzll(word));
        octomap::OcTreeKey k;
        k[2] = static_cast<octomap::key_type>(lo_[2] + i % size_[2]);
        i /= size_[2];
        k[1] = static_cast<octomap::key_type>(lo_[1] + i % size_[1]);
        k[0] = static_cast<octomap::key_type>(lo_[0] + i / size_[1]);
        fn(k);
      }
    }
  }

 private:
  size_t index(const octomap::OcTreeKey& k) const {
    return ((static_cast<size_t>(k[0] - lo_[0]) * size_[1]) + static_cast<size_t>(k[1] - lo_[1])) * size_[2] +
           static_cast<size_t>(k[2] - lo_[2]);
  }
  size_t lo_[3] = {0, 0, 0};
  size_t size_[3] = {1, 1, 1};
  std::vector<uint64_t> bits_;
};

}  // namespace internal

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

constexpr size_t kMaxGridCells = size_t{1} << 28;  // 32 MiB of bits: a frame's rays over 6 m at 1 cm
constexpr size_t kMaxSettledCells = size_t{1} << 28;  // 32 MiB of bits: a workspace box of 268 m^3 at 1 cm

/// Marks the voxels of `free` that the ray from a frame's reading at `end` back to its camera at
/// `origin` passes.
void mark_free_towards_camera(const octomap::OcTree& tree, internal::KeyGrid& free, const octomap::point3d& end,
                              const octomap::point3d& origin) {
  // A 3-D DDA in key space (as OctoMap's computeRayKeys, Amanatides and Woo), walked from the
  // surface back to the camera, marking as it goes without a key list. It stops where the ray
  // leaves the workspace box, and where it has run along voxels that other rays of this frame
  // marked for a while: those rays went on to the same camera, within a voxel of this one's path.
  // The rays of a frame converge on the camera, so most of every ray is shared with its
  // neighbours'.
  const double res = tree.getResolution();
  octomap::OcTreeKey key = tree.coordToKey(end);
  const octomap::OcTreeKey last = tree.coordToKey(origin);
  const octomap::point3d d = origin - end;
  const double length = d.norm();
  if (length <= 0 || key == last) return;
  int step[3];
  double t_max[3], t_delta[3];
  for (int i = 0; i < 3; ++i) {
    const double dir = d(static_cast<unsigned>(i)) / length;
    step[i] = dir > 0 ? 1 : dir < 0 ? -1 : 0;
    if (step[i] == 0) {
      t_max[i] = t_delta[i] = std::numeric_limits<double>::infinity();
      continue;
    }
    const double border = tree.keyToCoord(key[static_cast<unsigned>(i)]) + step[i] * 0.5 * res;
    t_max[i] = (border - end(static_cast<unsigned>(i))) / dir;
    t_delta[i] = res / std::abs(dir);
  }
  // Voxels in a row that a ray of this frame marked before. After 32 the ray has joined another
  // one's path for good: on the benchmark's frame stopping there leaves 5 of 103 720 voxels
  // unknown (they stay unseen, never wrongly free) and takes the update from 10.0 to 7.5 ms; after
  // 4, 3.5 % were lost.
  int shared = 0;
  constexpr int kShared = 32;
  while (true) {
    const int dim = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if (t_max[dim] > length) return;  // the camera's own voxel is reached
    key[static_cast<unsigned>(dim)] = static_cast<octomap::key_type>(key[static_cast<unsigned>(dim)] + step[dim]);
    t_max[dim] += t_delta[dim];
    // A ray that passes the camera's voxel by a corner (rounding) ends beside it, at the box's rim.
    if (key == last || !tree.inBBX(key) || !free.holds(key)) return;
    if (free.contains(key)) {
      if (++shared >= kShared) return;
      continue;
    }
    shared = 0;
    free.insert(key);
  }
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
    : config_(config),
      tree_(std::make_unique<octomap::OcTree>(resolution)),
      occupied_(std::make_unique<internal::KeyGrid>()),
      free_(std::make_unique<internal::KeyGrid>()),
      settled_free_(std::make_unique<internal::KeyGrid>()) {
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
  // The voxels at the free clamp, over the whole workspace box (a bit each: 13.5 MB for the
  // default 6 x 6 x 3 m at 1 cm). None where the box is too large to hold them: then every free
  // voxel is updated, as OctoMap would.
  octomap::OcTreeKey klo, khi;
  has_settled_ = tree_->coordToKeyChecked(lo, klo) && tree_->coordToKeyChecked(hi, khi) &&
                 settled_free_->reset(klo, khi, kMaxSettledCells);
}

tl::expected<FrameFusion, std::string> SceneMap::insert(const std::vector<Eigen::Vector3f>& points,
                                                        const Eigen::Vector3d& origin,
                                                        const std::vector<Eigen::Vector3f>& robot_points) {
  const auto start = std::chrono::steady_clock::now();
  const octomap::point3d o = to_point(origin);
  // The readings the map uses: inside the workspace box and within range (as OctoMap's own
  // computeUpdate with a bounding box), and the box of keys their rays can touch.
  std::vector<octomap::point3d> ends;
  ends.reserve(points.size() + robot_points.size());
  octomap::OcTreeKey lo, hi, key;
  if (!tree_->coordToKeyChecked(o, lo)) {
    return tl::unexpected(fmt::format("the frame was not added to the map: its camera at ({:.2f}, {:.2f}, {:.2f}) m "
                                      "is outside what an OctoMap can hold",
                                      origin.x(), origin.y(), origin.z()));
  }
  hi = lo;
  const double max_range_sq = config_.max_range * config_.max_range;
  const auto take = [&](const Eigen::Vector3f& p) {
    const octomap::point3d e(p.x(), p.y(), p.z());
    if (!tree_->inBBX(e) || (e - o).norm_sq() > max_range_sq || !tree_->coordToKeyChecked(e, key)) return;
    ends.push_back(e);
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], key[i]);
      hi[i] = std::max(hi[i], key[i]);
    }
  };
  for (const auto& p : points) take(p);
  const size_t surfaces = ends.size();  // the rest are the robot's
  for (const auto& p : robot_points) take(p);
  if (!occupied_->reset(lo, hi, kMaxGridCells) || !free_->reset(lo, hi, kMaxGridCells)) {
    return tl::unexpected(
        fmt::format("the frame was not added to the map: its rays span more than {} voxels (the "
                    "camera at ({:.2f}, {:.2f}, {:.2f}) m); shrink planner.scene.max_range",
                    kMaxGridCells, origin.x(), origin.y(), origin.z()));
  }
  for (size_t i = 0; i < ends.size(); ++i) {
    const octomap::OcTreeKey k = tree_->coordToKey(ends[i]);
    if (i < surfaces) {
      occupied_->insert(k);
    } else {
      free_->insert(k);
    }
    mark_free_towards_camera(*tree_, *free_, ends[i], o);
  }
  // Occupied wins over free within a frame; each new key can add at most one leaf.
  std::vector<octomap::OcTreeKey> free_keys, occupied_keys;
  free_->each([&](const octomap::OcTreeKey& k) {
    if (!occupied_->contains(k)) free_keys.push_back(k);
  });
  occupied_->each([&](const octomap::OcTreeKey& k) { occupied_keys.push_back(k); });
  const size_t could_hold = tree_->getNumLeafNodes() + free_keys.size() + occupied_keys.size();
  if (could_hold > static_cast<size_t>(config_.max_voxels)) {
    return tl::unexpected(fmt::format(
        "the frame was not added to the map: the map holds {} voxels and this frame could add {} more, past "
        "planner.scene.max_voxels ({}); clear the map, shrink planner.scene.workspace_min/max or raise the limit",
        tree_->getNumLeafNodes(), free_keys.size() + occupied_keys.size(), config_.max_voxels));
  }
  // A voxel already at the free clamp stays there under another miss: it is not updated again,
  // which in a kept map of a still scene is nearly every voxel a frame sees through.
  const float free_clamp = tree_->getClampingThresMinLog();
  for (const auto& k : free_keys) {
    if (has_settled_ && settled_free_->contains(k)) continue;
    const octomap::OcTreeNode* node = tree_->updateNode(k, false, true);
    if (has_settled_ && node && node->getLogOdds() <= free_clamp) settled_free_->insert(k);
  }
  for (const auto& k : occupied_keys) {
    tree_->updateNode(k, true, true);
    if (has_settled_) settled_free_->erase(k);
  }
  tree_->updateInnerOccupancy();
  // Never pruned: eight occupied voxels would become one leaf of twice the size, which the
  // collision checks must take as a whole (perception's own maps are never pruned either), and
  // pruned free space is split again by the next frame that touches it. The map stays bounded by
  // planner.scene.max_voxels.
  ++frames_;
  FrameFusion out;
  out.occupied = occupied_keys.size();
  out.free = free_keys.size();
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

Knowledge SceneMap::at(const Eigen::Vector3d& p) const {
  octomap::OcTreeKey key;
  // The box by keys, as the map's updates take it: a voxel the box's face cuts is in it.
  if (!tree_->coordToKeyChecked(to_point(p), key) || !tree_->inBBX(key)) return Knowledge::Unknown;
  const octomap::OcTreeNode* node = tree_->search(key);
  if (!node) return Knowledge::Unknown;
  return tree_->isNodeOccupied(node) ? Knowledge::Occupied : Knowledge::Free;
}

std::vector<Eigen::Vector3d> SceneMap::unseen_border(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
  // The keys of the box, one voxel wider on each side so that the neighbours of its free voxels
  // are in it too.
  std::vector<Eigen::Vector3d> out;
  const double res = tree_->getResolution();
  octomap::OcTreeKey klo, khi;
  if (!tree_->coordToKeyChecked(to_point(lo - Eigen::Vector3d::Constant(res)), klo) ||
      !tree_->coordToKeyChecked(to_point(hi + Eigen::Vector3d::Constant(res)), khi)) {
    return out;
  }
  internal::KeyGrid known, border;
  if (!known.reset(klo, khi, kMaxGridCells) || !border.reset(klo, khi, kMaxGridCells)) return out;
  const auto inside = [&](const octomap::OcTreeKey& k) {
    for (unsigned i = 0; i < 3; ++i) {
      if (k[i] <= klo[i] || k[i] >= khi[i]) return false;  // the box's own voxels, not its rim
    }
    return true;
  };
  // The map is never pruned (insert()): every leaf is one voxel.
  std::vector<octomap::OcTreeKey> free_keys;
  for (auto it = tree_->begin_leafs_bbx(klo, khi), end = tree_->end_leafs_bbx(); it != end; ++it) {
    const octomap::OcTreeKey k = it.getKey();
    known.insert(k);
    if (!tree_->isNodeOccupied(*it) && inside(k)) free_keys.push_back(k);
  }
  size_t found = 0;
  for (const octomap::OcTreeKey& k : free_keys) {
    for (unsigned axis = 0; axis < 3; ++axis) {
      for (int step : {-1, 1}) {
        octomap::OcTreeKey n = k;
        n[axis] = static_cast<octomap::key_type>(n[axis] + step);
        if (known.contains(n) || border.contains(n)) continue;
        border.insert(n);
        ++found;
      }
    }
  }
  out.reserve(found);
  border.each([&](const octomap::OcTreeKey& k) {
    out.emplace_back(tree_->keyToCoord(k[0]), tree_->keyToCoord(k[1]), tree_->keyToCoord(k[2]));
  });
  return out;
}

size_t SceneMap::voxels() const { return tree_->getNumLeafNodes(); }

std::vector<uint8_t> SceneMap::bytes() const {
  std::ostringstream out(std::ios::binary);
  tree_->writeBinaryConst(out);
  const std::string s = out.str();
  return std::vector<uint8_t>(s.begin(), s.end());
}

tl::expected<void, std::string> SceneMap::write(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) return tl::unexpected("cannot write '" + path + "'");
  if (!tree_->writeBinaryConst(out) || !out.flush()) return tl::unexpected("writing '" + path + "' failed");
  return {};
}

std::vector<Eigen::Vector3f> voxel_centres(const std::vector<Eigen::Vector3f>& points, double resolution) {
  const octomap::OcTree grid(resolution);  // no nodes: its keys only
  octomap::KeySet seen;
  std::vector<Eigen::Vector3f> out;
  out.reserve(points.size());
  for (const auto& p : points) {
    octomap::OcTreeKey key;
    if (!grid.coordToKeyChecked(p.x(), p.y(), p.z(), key) || !seen.insert(key).second) continue;
    const octomap::point3d c = grid.keyToCoord(key);
    out.emplace_back(c.x(), c.y(), c.z());
  }
  return out;
}

std::unique_ptr<octomap::OcTree> coarser_map(const octomap::OcTree& map, double resolution) {
  auto out = std::make_unique<octomap::OcTree>(resolution);
  const float hit = out->getProbHitLog();
  for (const auto& c : voxel_centres(occupied_centres(map), resolution)) {
    out->setNodeValue(octomap::point3d(c.x(), c.y(), c.z()), hit, true);
  }
  out->updateInnerOccupancy();
  return out;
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
          out.emplace_back(static_cast<float>(it.getX() + first + i * res),
                           static_cast<float>(it.getY() + first + j * res),
                           static_cast<float>(it.getZ() + first + k * res));
  }
  return out;
}

}  // namespace graspd::planner
