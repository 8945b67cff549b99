#pragma once
/// @file
/// Percentiles over a sliding window of latencies.

#include <chrono>
#include <cstddef>
#include <vector>

namespace graspd {

/// Keeps the last `capacity` samples; percentile() sorts a copy (called at status rate only).
class LatencyWindow {
 public:
  explicit LatencyWindow(size_t capacity = 1024) : capacity_(capacity) { samples_.reserve(capacity); }
  void add(double ms);
  /// The p-quantile (p in [0, 1]) by nearest rank; 0 when empty.
  double percentile(double p) const;
  size_t size() const { return samples_.size(); }

 private:
  size_t capacity_;
  size_t next_ = 0;
  std::vector<double> samples_;
};

/// Milliseconds since `start` (steady clock).
inline double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// Nearest-rank quantile of a sample set (copies and sorts); 0 for an empty set.
double quantile(std::vector<double> values, double p);

}  // namespace graspd
