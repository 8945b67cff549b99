#pragma once
/// @file
/// The perception stage of the one pipeline (docs/architecture.md "One pipeline"): everything graspd does with a frame
/// before inference, without DDS. graspd-perception calls it for every frame it takes off the
/// wire, and graspd-bench --in-process for every frame the simulated camera renders, so a
/// benchmark figure is a figure of the service.

#include <memory>
#include <string>

#include <tl/expected.hpp>

#include "graspd/common/sight_lines.hpp"
#include "graspd/perception/config.hpp"
#include "graspd/perception/depth_frame.hpp"
#include "graspd/perception/frame_averager.hpp"

namespace octomap {
class OcTree;
}

namespace graspd::perception {

/// One frame after perception: what inference sees and what the planner checks against.
struct PreparedFrame {
  ValidFrame frame;          ///< depth in metres, averaged over its stream, clipped to the range
  size_t valid_pixels = 0;   ///< readings left within [min_depth, max_depth]
  std::unique_ptr<octomap::OcTree> map;  ///< occupied space in the base frame
  /// Where the frame saw through, from its averaged depth before the clipping (a reading beyond
  /// the range still saw through what lies in front of it), in blocks of kSightBlock pixels; empty
  /// when the stage keeps no sight lines. Made with the map: only the planner reads it.
  SightLines sight;
  /// The averaged depth before the clipping, kept from prepare_frame() for the sight lines until
  /// build_map() has made them (then empty).
  cv::Mat1f unclipped;
  double prepare_ms = 0;     ///< validation, conversion, averaging, clipping
  double map_ms = 0;         ///< the OctoMap and the sight lines

  PreparedFrame();
  PreparedFrame(PreparedFrame&&) noexcept;
  PreparedFrame& operator=(PreparedFrame&&) noexcept;
  ~PreparedFrame();
};

/// Pixels per side of a block of a frame's SightLines: 320 x 240 blocks at 640 x 480 (154 kB on the
/// wire), a block 3.8 mm wide at 1 m. (At 4 pixels, the blocks beside an object's edge took the
/// object's depth for the fingers' place beside it.)
inline constexpr int kSightBlock = 2;

class PerceptionStage {
 public:
  /// `sight_lines`: keep each frame's SightLines, which only the planner's unseen-space rule reads
  /// (planner.unseen_space other than "free").
  explicit PerceptionStage(const PerceptionConfig& config, bool sight_lines = false);

  /// Validates and converts one frame as a client sent it (the error says what to fix, prefixed
  /// "invalid frame: "), averages it with the recent frames of `stream_id`
  /// (perception.average_frames; an empty id is never averaged), clips it to the depth range
  /// (a frame with no reading left is invalid) and builds its collision map.
  tl::expected<PreparedFrame, std::string> prepare(const DepthFrameView& frame, const std::string& stream_id);

  /// prepare() in two steps, so that inference can start on the frame while the map is built:
  /// everything but the map and the sight lines (`map` stays null) ...
  tl::expected<PreparedFrame, std::string> prepare_frame(const DepthFrameView& frame, const std::string& stream_id);
  /// ... then the map and the sight lines (sets `map`, `sight` and `map_ms`).
  void build_map(PreparedFrame& prepared) const;

 private:
  PerceptionConfig config_;
  bool sight_lines_;
  FrameAverager averager_;
};

}  // namespace graspd::perception
