#include "graspd/perception/frame_averager.hpp"

#include <cmath>
#include <limits>

namespace graspd::perception {

cv::Mat1f FrameAverager::add(const std::string& stream, const cv::Mat1f& depth,
                             std::chrono::steady_clock::time_point now) {
  if (frames_ <= 1 || stream.empty()) return depth;
  auto& history = streams_[stream];
  while (!history.empty() &&
         (now - history.front().time > max_age_ || history.front().depth.size() != depth.size())) {
    history.pop_front();
  }
  // Frames of another size belong to a reconfigured camera: start over.
  if (!history.empty() && history.back().depth.size() != depth.size()) history.clear();
  history.push_back({now, depth.clone()});
  while (static_cast<int>(history.size()) > frames_) history.pop_front();
  if (history.size() == 1) return depth;

  cv::Mat1f mean(depth.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int r = 0; r < depth.rows; ++r) {
    float* out = mean.ptr<float>(r);
    for (int c = 0; c < depth.cols; ++c) {
      float sum = 0;
      int n = 0;
      for (const auto& e : history) {
        const float z = e.depth(r, c);
        if (!std::isnan(z)) {
          sum += z;
          ++n;
        }
      }
      out[c] = n > 0 ? sum / static_cast<float>(n) : nan;
    }
  }
  return mean;
}

size_t FrameAverager::held(const std::string& stream) const {
  auto it = streams_.find(stream);
  return it == streams_.end() ? 0 : it->second.size();
}

}  // namespace graspd::perception
