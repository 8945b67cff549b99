#include "graspd/sim/depth_noise.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <opencv2/imgproc.hpp>

namespace graspd::sim {

bool DepthNoiseConfig::validate() const {
  return baseline > 0 && jitter_sigma_px >= 0 && disparity_step > 0 && window >= 1 && window % 2 == 1 &&
         dot_density > 0 && dot_density <= 1 && min_dot_fraction >= 0 && min_dot_fraction <= 1 && agreement > 0 &&
         band_constant > 0 && min_range > 0 && max_range > min_range;
}

cv::Mat1f add_depth_noise(const cv::Mat1f& depth, double fx, const DepthNoiseConfig& c, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> jitter(0.0f, static_cast<float>(c.jitter_sigma_px));
  std::normal_distribution<double> unit(0.0, 1.0);
  std::bernoulli_distribution dot(c.dot_density);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int rows = depth.rows, cols = depth.cols;

  // 1. Jitter the sampling positions and resample bilinearly; a sample touching a missing pixel
  //    is missing (its validity, resampled alike, falls below 1).
  cv::Mat1f map_x(rows, cols), map_y(rows, cols), filled(rows, cols), valid(rows, cols);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      map_x(v, u) = static_cast<float>(u) + jitter(rng);
      map_y(v, u) = static_cast<float>(v) + jitter(rng);
      const float z = depth(v, u);
      const bool ok = !std::isnan(z);
      filled(v, u) = ok ? z : 0.0f;
      valid(v, u) = ok ? 1.0f : 0.0f;
    }
  cv::Mat1f shifted, shifted_valid;
  cv::remap(filled, shifted, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::remap(valid, shifted_valid, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));

  // 2. Disparity, quantised.
  const double fb = fx * c.baseline;
  cv::Mat1f disparity(rows, cols);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      const float z = shifted(v, u);
      disparity(v, u) = (shifted_valid(v, u) > 0.999f && z > 0)
                            ? static_cast<float>(std::round(fb / z / c.disparity_step) * c.disparity_step)
                            : nan;
    }

  // 3. Dot-pattern filter: inverse-square weighted window mean over the dots; a pixel keeps the
  //    (quantised) mean where enough of its dots are valid and agree with it.
  cv::Mat1b dots(rows, cols);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) dots(v, u) = dot(rng) ? 1 : 0;
  const int h = c.window / 2;
  std::vector<float> weight(static_cast<size_t>(c.window * c.window));
  for (int y = -h; y <= h; ++y)
    for (int x = -h; x <= h; ++x) weight[static_cast<size_t>((y + h) * c.window + x + h)] = 1.0f / (1.0f + x * x + y * y);
  cv::Mat1f filtered(rows, cols, nan);
#pragma omp parallel for schedule(static)
  for (int v = h; v < rows - h; ++v) {
    for (int u = h; u < cols - h; ++u) {
      if (std::isnan(disparity(v, u))) continue;
      float sum = 0, wsum = 0;
      int n_dots = 0, n_valid = 0;
      for (int y = -h; y <= h; ++y)
        for (int x = -h; x <= h; ++x) {
          if (!dots(v + y, u + x)) continue;
          ++n_dots;
          const float d = disparity(v + y, u + x);
          if (std::isnan(d)) continue;
          const float w = weight[static_cast<size_t>((y + h) * c.window + x + h)];
          sum += w * d;
          wsum += w;
          ++n_valid;
        }
      if (n_dots == 0 || n_valid < c.min_dot_fraction * n_dots) continue;
      const float mean = sum / wsum;
      int agree = 0;
      for (int y = -h; y <= h; ++y)
        for (int x = -h; x <= h; ++x) {
          if (!dots(v + y, u + x)) continue;
          const float d = disparity(v + y, u + x);
          const float w = weight[static_cast<size_t>((y + h) * c.window + x + h)];
          if (!std::isnan(d) && std::abs(d - mean) * w < c.agreement) ++agree;
        }
      if (agree < c.min_dot_fraction * n_dots) continue;
      filtered(v, u) = static_cast<float>(std::round(mean / c.disparity_step) * c.disparity_step);
    }
  }

  // 4. Back to depth, then banding in centimetres.
  cv::Mat1f out(rows, cols, nan);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      const float d = filtered(v, u);
      if (std::isnan(d) || d <= 0) continue;
      const double z_cm = std::round(fb / d * 100.0);
      if (z_cm <= 0) continue;
      const double banded_cm = c.band_constant / std::round(c.band_constant / z_cm + unit(rng) / 6.0 + 0.5);
      const double z = banded_cm / 100.0;
      if (z >= c.min_range && z <= c.max_range) out(v, u) = static_cast<float>(z);
    }
  return out;
}

}  // namespace graspd::sim
