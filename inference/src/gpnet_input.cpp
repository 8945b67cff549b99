#include "graspd/inference/gpnet_input.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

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

GpnetHead::GpnetHead(const float* data, int input_rows, int input_cols, int stride)
    : data_(data), stride_(stride), rows_(input_rows / stride), cols_(input_cols / stride) {}

cv::Mat1f GpnetHead::quality_logits() const {
  cv::Mat1f full;
  quality_logits(full);
  return full;
}

void GpnetHead::quality_logits(cv::Mat1f& out) const {
  // cv::resize's bilinear upsampling samples at (x + 0.5) / s - 0.5, clamped to the border: ONNX
  // Resize's and libtorch's half-pixel mode.
  const cv::Mat1f plane(rows_, cols_, const_cast<float*>(data_));
  cv::resize(plane, out, cv::Size(cols_ * stride_, rows_ * stride_), 0, 0, cv::INTER_LINEAR);
}

GpnetHead::Pixel GpnetHead::at(int u, int v) const {
  // The bilinear weights of the upsampled pixel (u, v), as quality_logits() computes them.
  const auto source = [this](int x, int size, int& x0, int& x1, float& t) {
    const float s = std::max(0.0f, (static_cast<float>(x) + 0.5f) / static_cast<float>(stride_) - 0.5f);
    x0 = std::min(static_cast<int>(s), size - 1);
    x1 = std::min(x0 + 1, size - 1);
    t = s - static_cast<float>(x0);
  };
  int u0, u1, v0, v1;
  float tu, tv;
  source(u, cols_, u0, u1, tu);
  source(v, rows_, v0, v1, tv);
  const size_t plane = static_cast<size_t>(rows_) * static_cast<size_t>(cols_);
  const auto sample = [&](int channel) {
    const float* p = data_ + static_cast<size_t>(channel) * plane;
    const auto px = [&](int r, int c) {
      return p[static_cast<size_t>(r) * static_cast<size_t>(cols_) + static_cast<size_t>(c)];
    };
    const float top = px(v0, u0) + tu * (px(v0, u1) - px(v0, u0));
    const float bottom = px(v1, u0) + tu * (px(v1, u1) - px(v1, u0));
    return top + tv * (bottom - top);
  };
  Pixel out{};
  out.quality = gpnet_sigmoid(sample(0));
  float norm = kGpnetRotationEpsilon;
  for (int i = 0; i < 4; ++i) {
    out.rotation[static_cast<size_t>(i)] = sample(1 + i);
    norm += out.rotation[static_cast<size_t>(i)] * out.rotation[static_cast<size_t>(i)];
  }
  norm = std::sqrt(norm);
  for (float& q : out.rotation) q /= norm;
  out.width = gpnet_sigmoid(sample(5));
  return out;
}

}  // namespace graspd::inference
