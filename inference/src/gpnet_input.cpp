#include "graspd/inference/gpnet_input.hpp"

namespace graspd::inference {

void prepare_gpnet_input(const cv::Mat1f& depth, const GpnetInputConfig& c, float* out) {
  const auto plane = static_cast<size_t>(depth.rows) * static_cast<size_t>(depth.cols);
  float* scaled = out;
  float* valid = out + plane;
  const float min = static_cast<float>(c.min_depth);
  const float scale = static_cast<float>(1.0 / (c.max_depth - c.min_depth));
  for (int v = 0; v < depth.rows; ++v) {
    const float* row = depth[v];
    for (int u = 0; u < depth.cols; ++u) {
      const bool ok = gpnet_valid_depth(row[u], c);
      *scaled++ = ok ? (row[u] - min) * scale : 0.0f;
      *valid++ = ok ? 1.0f : 0.0f;
    }
  }
}

std::vector<float> prepare_gpnet_input(const cv::Mat1f& depth, const GpnetInputConfig& config) {
  std::vector<float> out(static_cast<size_t>(kGpnetInputChannels) * static_cast<size_t>(depth.total()));
  prepare_gpnet_input(depth, config, out.data());
  return out;
}

}  // namespace graspd::inference
