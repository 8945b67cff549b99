#include "graspd/common/sight_lines.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspd {

namespace {

/// Each 0 (no reading) of a rows x columns grid replaced by the smallest reading within `r` of it
/// in rows and columns; where there is none it stays 0. A square minimum, taken as two passes.
void fill_holes(std::vector<float>& grid, int rows, int columns, int r) {
  if (r <= 0) return;
  const float inf = std::numeric_limits<float>::infinity();
  const auto at = [&](std::vector<float>& g, int row, int c) -> float& {
    return g[static_cast<size_t>(row) * static_cast<size_t>(columns) + static_cast<size_t>(c)];
  };
  std::vector<float> readings(grid.size()), across(grid.size());
  for (size_t i = 0; i < grid.size(); ++i) readings[i] = grid[i] > 0 ? grid[i] : inf;
  for (int row = 0; row < rows; ++row)
    for (int c = 0; c < columns; ++c) {
      float m = inf;
      for (int k = std::max(0, c - r); k <= std::min(columns - 1, c + r); ++k) m = std::min(m, at(readings, row, k));
      at(across, row, c) = m;
    }
  for (int row = 0; row < rows; ++row)
    for (int c = 0; c < columns; ++c) {
      if (at(grid, row, c) > 0) continue;
      float m = inf;
      for (int k = std::max(0, row - r); k <= std::min(rows - 1, row + r); ++k) m = std::min(m, at(across, k, c));
      if (std::isfinite(m)) at(grid, row, c) = m;
    }
}

}  // namespace

SightLines::SightLines(const float* depth, const PinholeCamera& camera, const Eigen::Isometry3d& T_base_camera,
                       int block, int fill_px, bool see_through_wide_holes)
    : block_(std::max(1, block)),
      columns_(blocks(camera.width, block_)),
      rows_(blocks(camera.height, block_)),
      camera_(camera),
      T_base_camera_(T_base_camera),
      T_camera_base_(T_base_camera.inverse()) {
  if (!depth || camera.width <= 0 || camera.height <= 0) {
    columns_ = rows_ = 0;
    return;
  }
  nearest_.assign(static_cast<size_t>(columns_) * static_cast<size_t>(rows_), std::numeric_limits<float>::infinity());
  for (int v = 0; v < camera.height; ++v) {
    const float* row = depth + static_cast<size_t>(v) * static_cast<size_t>(camera.width);
    float* out = nearest_.data() + static_cast<size_t>(v / block_) * static_cast<size_t>(columns_);
    for (int u = 0; u < camera.width; ++u) {
      const float d = row[u];
      float& n = out[u / block_];
      // No reading (NaN fails the comparison too): nothing along this line was seen, and the
      // block's 0 stays (a reading's min with it is 0).
      n = d > 0 ? std::min(n, d) : 0.0f;
    }
  }
  for (float& n : nearest_) {
    if (!std::isfinite(n)) n = 0.0f;
  }
  fill_holes(nearest_, rows_, columns_, (std::max(0, fill_px) + block_ - 1) / block_);
  if (see_through_wide_holes) {
    for (float& n : nearest_) {
      if (n == 0.0f) n = kFar;
    }
  }
}

SightLines::SightLines(std::vector<float> nearest, int block, const PinholeCamera& camera,
                       const Eigen::Isometry3d& T_base_camera)
    : nearest_(std::move(nearest)),
      block_(std::max(1, block)),
      columns_(blocks(camera.width, block_)),
      rows_(blocks(camera.height, block_)),
      camera_(camera),
      T_base_camera_(T_base_camera),
      T_camera_base_(T_base_camera.inverse()) {
  if (camera.width <= 0 || camera.height <= 0 ||
      nearest_.size() != static_cast<size_t>(columns_) * static_cast<size_t>(rows_)) {
    nearest_.clear();
    columns_ = rows_ = 0;
  }
}

std::vector<uint16_t> SightLines::nearest_mm() const {
  std::vector<uint16_t> out(nearest_.size());
  for (size_t i = 0; i < out.size(); ++i) {
    // Rounded down: the reading comes no farther, so nothing behind it is called seen.
    out[i] = static_cast<uint16_t>(std::min(65535.0f, std::floor(nearest_[i] * 1000.0f)));
  }
  return out;
}

std::vector<float> SightLines::from_mm(const std::vector<uint16_t>& mm) {
  std::vector<float> out(mm.size());
  for (size_t i = 0; i < mm.size(); ++i) out[i] = 0.001f * static_cast<float>(mm[i]);
  return out;
}

bool SightLines::seen_free(const Eigen::Vector3d& p_base) const {
  if (nearest_.empty()) return false;
  const Eigen::Vector3d p = T_camera_base_ * p_base;
  if (!(p.z() > 0)) return false;
  const Eigen::Vector2d uv = camera_.project(p);
  if (!camera_.contains(uv.x(), uv.y())) return false;
  const int c = static_cast<int>(uv.x()) / block_, r = static_cast<int>(uv.y()) / block_;
  const float reading = nearest_[static_cast<size_t>(r) * static_cast<size_t>(columns_) + static_cast<size_t>(c)];
  return reading > 0 && p.z() < reading;
}

}  // namespace graspd
