/// @file
/// What a hostile or broken participant can send graspd: the raw bytes of a DepthFrame on
/// graspd/v1/depth_frame, deserialised by Cyclone with graspd's type, then validated and
/// converted by perception exactly as its worker does (the daemon forwards frames unchanged).

#include <cstddef>
#include <cstdint>

#include "harness.hpp"
#include "cdr_sample.hpp"
#include "graspd/perception/frame_view.hpp"

using namespace graspd;

GRASPD_FUZZ_HARNESS(depth_frame) {
  static fuzz::CdrSample<graspd_v1_DepthFrame> decoder(graspd_v1_DepthFrame_desc, "graspd_fuzz/depth_frame");
  static const PerceptionConfig config{};
  const graspd_v1_DepthFrame* frame = decoder.decode(data, size);
  if (!frame) return 0;
  auto valid = perception::validate_frame(perception::view_of(*frame), config);
  if (!valid) return 0;
  perception::clip_depth_range(valid->depth, config.min_depth, config.max_depth);
  ++fuzz::accepted;
  return 0;
}
