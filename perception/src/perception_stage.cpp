#include "graspd/perception/perception_stage.hpp"

#include <chrono>

#include <fmt/format.h>
#include <octomap/OcTree.h>

#include "graspd/perception/collision_map.hpp"

namespace graspd::perception {
namespace {
double ms_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
}  // namespace

PreparedFrame::PreparedFrame() = default;
PreparedFrame::PreparedFrame(PreparedFrame&&) noexcept = default;
PreparedFrame& PreparedFrame::operator=(PreparedFrame&&) noexcept = default;
PreparedFrame::~PreparedFrame() = default;

PerceptionStage::PerceptionStage(const PerceptionConfig& config, bool sight_lines)
    : config_(config), sight_lines_(sight_lines), averager_(config.average_frames, std::chrono::duration<double>(config.average_max_age_s)) {}

tl::expected<PreparedFrame, std::string> PerceptionStage::prepare(const DepthFrameView& view,
                                                                  const std::string& stream_id) {
  auto prepared = prepare_frame(view, stream_id);
  if (prepared) build_map(*prepared);
  return prepared;
}

tl::expected<PreparedFrame, std::string> PerceptionStage::prepare_frame(const DepthFrameView& view,
                                                                        const std::string& stream_id) {
  const auto start = std::chrono::steady_clock::now();
  auto valid = validate_frame(view, config_);
  if (!valid) return tl::unexpected("invalid frame: " + valid.error());
  PreparedFrame out;
  out.frame = std::move(*valid);
  // The averager keeps its own copies, so clipping below never changes its history.
  out.frame.depth = averager_.add(stream_id, out.frame.depth);
  if (sight_lines_) out.unclipped = out.frame.depth.clone();  // continuous
  out.valid_pixels = clip_depth_range(out.frame.depth, config_.min_depth, config_.max_depth);
  if (out.valid_pixels == 0) {
    return tl::unexpected(
        fmt::format("invalid frame: no depth reading within [{}, {}] m", config_.min_depth, config_.max_depth));
  }
  out.prepare_ms = ms_between(start, std::chrono::steady_clock::now());
  return out;
}

void PerceptionStage::build_map(PreparedFrame& out) const {
  const auto start = std::chrono::steady_clock::now();
  out.map = build_collision_map(out.frame.depth, out.frame.camera, out.frame.T_base_camera, config_.octomap_resolution,
                                config_.octomap_pixel_stride);
  if (!out.unclipped.empty()) {
    out.sight = SightLines(out.unclipped.ptr<float>(0), out.frame.camera, out.frame.T_base_camera, kSightBlock,
                           config_.sight_hole_fill_px, config_.sight_wide_holes == "seen_through");
    out.unclipped.release();
  }
  out.map_ms = ms_between(start, std::chrono::steady_clock::now());
}

}  // namespace graspd::perception
