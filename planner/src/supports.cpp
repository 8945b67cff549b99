#include "graspd/planner/supports.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <octomap/OcTree.h>

#include "graspd/common/geometry.hpp"
#include "graspd/common/sight_lines.hpp"

namespace graspd::planner {

Supports::Supports(const octomap::OcTree& map, const SightLines& sight, const SupportConfig& config)
    : sight_(&sight), thickness_(config.thickness) {
  if (sight.empty() || !(config.thickness > 0) || map.size() == 0) return;
  const double res = map.getResolution();
  const double camera_z = sight.T_base_camera().translation().z();
  double min_x, min_y, min_z, max_x, max_y, max_z;
  map.getMetricMin(min_x, min_y, min_z);
  map.getMetricMax(max_x, max_y, max_z);
  // How many voxels each horizontal layer holds (a leaf k voxels wide counts k^2).
  const auto layer_of = [&](double z) { return static_cast<long>(std::floor((z - min_z) / res)); };
  std::vector<double> voxels(static_cast<size_t>(layer_of(max_z) + 2), 0.0);
  for (auto it = map.begin_leafs(), end = map.end_leafs(); it != end; ++it) {
    if (!map.isNodeOccupied(*it)) continue;
    const double k = it.getSize() / res;
    const long i = std::clamp(layer_of(it.getZ()), 0L, static_cast<long>(voxels.size()) - 1);
    voxels[static_cast<size_t>(i)] += k * k;
  }
  // A support's face is one layer of voxels, or two or three where the depth's noise spreads it:
  // the runs of three layers that hold the most, each apart from the others.
  const double min_voxels = config.min_area / (res * res);
  const auto at = [&](long i) { return i < 0 || i >= static_cast<long>(voxels.size()) ? 0.0 : voxels[static_cast<size_t>(i)]; };
  std::vector<std::pair<double, long>> runs;  // (voxels in layers i - 1 .. i + 1, i)
  for (long i = 0; i < static_cast<long>(voxels.size()); ++i) {
    const double n = at(i - 1) + at(i) + at(i + 1);
    if (n >= min_voxels) runs.emplace_back(n, i);
  }
  std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<long> taken;
  for (const auto& run : runs) {
    const long i = run.second;
    if (std::any_of(taken.begin(), taken.end(), [&](long t) { return std::abs(t - i) <= 2; })) continue;
    taken.push_back(i);
    // Its voxels: those whose centres lie in the three layers.
    const double z_lo = min_z + (i - 1) * res, z_hi = min_z + (i + 2) * res;
    double weight = 0, z_sum = 0;
    // Per column of voxels along x, the least and the greatest y: all the outline needs.
    std::vector<std::pair<double, double>> columns(static_cast<size_t>(std::ceil((max_x - min_x) / res)) + 1,
                                                   {std::numeric_limits<double>::infinity(),
                                                    -std::numeric_limits<double>::infinity()});
    const auto add = [&](double x, double y) {
      auto& [y_lo, y_hi] = columns[std::min(columns.size() - 1, static_cast<size_t>(std::max(0.0, (x - min_x) / res)))];
      y_lo = std::min(y_lo, y);
      y_hi = std::max(y_hi, y);
    };
    const octomap::point3d lo(static_cast<float>(min_x), static_cast<float>(min_y), static_cast<float>(z_lo + 0.25 * res));
    const octomap::point3d hi(static_cast<float>(max_x), static_cast<float>(max_y), static_cast<float>(z_hi - 0.25 * res));
    for (auto it = map.begin_leafs_bbx(lo, hi), end = map.end_leafs_bbx(); it != end; ++it) {
      if (!map.isNodeOccupied(*it) || it.getZ() < z_lo || it.getZ() >= z_hi) continue;
      const double size = it.getSize(), k = size / res;
      weight += k * k;
      z_sum += k * k * it.getZ();
      if (k > 1.5) {  // a larger leaf: its corners' voxels
        const double h = 0.5 * (size - res);
        for (const double dx : {-h, h})
          for (const double dy : {-h, h}) add(it.getX() + dx, it.getY() + dy);
      } else {
        add(it.getX(), it.getY());
      }
    }
    if (!(weight > 0)) continue;
    std::vector<Eigen::Vector2d> points;
    for (size_t c = 0; c < columns.size(); ++c) {
      if (columns[c].first > columns[c].second) continue;
      const double x = min_x + (static_cast<double>(c) + 0.5) * res;
      points.emplace_back(x, columns[c].first);
      points.emplace_back(x, columns[c].second);
    }
    SupportPlane plane;
    plane.top = z_sum / weight + 0.5 * res;
    // Seen from below it is a board's underside: what is hidden is above it, and the map's voxels
    // already hold what the camera saw of that board.
    if (plane.top >= camera_z) continue;
    plane.voxels = static_cast<size_t>(std::lround(weight));
    plane.outline = convex_hull_2d(std::move(points));
    if (plane.outline.size() < 3) continue;
    for (const auto& q : plane.outline) plane.bounds.extend(q);
    planes_.push_back(std::move(plane));
  }
  std::sort(planes_.begin(), planes_.end(), [](const auto& a, const auto& b) { return a.top < b.top; });
  if (!planes_.empty()) {
    lowest_ = planes_.front().top - thickness_;
    highest_ = planes_.back().top;
  }
}

bool Supports::solid(const Eigen::Vector3d& p) const {
  if (p.z() < lowest_ || p.z() > highest_) return false;
  for (const auto& plane : planes_) {
    if (p.z() > plane.top || p.z() < plane.top - thickness_) continue;
    if (!plane.bounds.contains(p.head<2>()) || !inside_outline(plane.outline, p.head<2>())) continue;
    if (!sight_->seen_free(p)) return true;
  }
  return false;
}

bool Supports::near(const Eigen::AlignedBox3d& box) const {
  for (const auto& plane : planes_) {
    if (box.max().z() < plane.top - thickness_ || box.min().z() > plane.top) continue;
    const Eigen::AlignedBox2d xy(box.min().head<2>(), box.max().head<2>());
    if (plane.bounds.intersects(xy)) return true;
  }
  return false;
}

}  // namespace graspd::planner
