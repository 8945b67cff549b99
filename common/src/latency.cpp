#include "graspd/common/latency.hpp"

#include <algorithm>
#include <cmath>

namespace graspd {

void LatencyWindow::add(double ms) {
  if (samples_.size() < capacity_) {
    samples_.push_back(ms);
  } else {
    samples_[next_] = ms;
    next_ = (next_ + 1) % capacity_;
  }
}

double LatencyWindow::percentile(double p) const { return quantile(samples_, p); }

double quantile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p * static_cast<double>(values.size()));
  const size_t index = static_cast<size_t>(std::clamp(rank, 1.0, static_cast<double>(values.size()))) - 1;
  return values[index];
}

}  // namespace graspd
