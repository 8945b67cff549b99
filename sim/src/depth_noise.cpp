#include "graspd/sim/depth_noise.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace graspd::sim {

namespace {

/// The dot filter's pixel block: kBlock floats in one SIMD register (GCC/Clang vector extensions;
/// an SSE register on baseline x86-64).
constexpr int kBlock = 4;
using Lanes = float __attribute__((vector_size(sizeof(float) * kBlock)));
using Mask = int32_t __attribute__((vector_size(sizeof(float) * kBlock)));

Lanes load(const float* p) {  // unaligned
  Lanes x;
  std::memcpy(&x, p, sizeof x);
  return x;
}
Lanes abs(Lanes x) { return reinterpret_cast<Lanes>(reinterpret_cast<Mask>(x) & 0x7fffffff); }
/// x where the mask is set, 0 elsewhere.
Lanes select(Mask m, Lanes x) { return reinterpret_cast<Lanes>(m & reinterpret_cast<Mask>(x)); }

}  // namespace

bool DepthNoiseConfig::validate() const {
  return baseline > 0 && jitter_sigma_px >= 0 && disparity_step > 0 && window >= 1 && window % 2 == 1 &&
         dot_density > 0 && dot_density <= 1 && min_dot_fraction >= 0 && min_dot_fraction <= 1 && agreement > 0 &&
         band_constant > 0 && min_range > 0 && max_range > min_range;
}

cv::Mat1f add_depth_noise(const cv::Mat1f& depth, double fx, const DepthNoiseConfig& c, uint64_t seed) {
  // OpenCV's generator fills whole images with normal (ziggurat) and uniform samples, ten times
  // faster than drawing them one by one from <random>; deterministic per seed all the same.
  cv::RNG rng(seed);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int rows = depth.rows, cols = depth.cols;

  // 1. Jitter the sampling positions and resample bilinearly; a sample touching a missing pixel
  //    is missing (its validity, resampled alike, falls below 1).
  cv::Mat1f map_x(rows, cols), map_y(rows, cols), filled(rows, cols), valid(rows, cols);
  rng.fill(map_x, cv::RNG::NORMAL, 0.0, c.jitter_sigma_px);
  rng.fill(map_y, cv::RNG::NORMAL, 0.0, c.jitter_sigma_px);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      map_x(v, u) += static_cast<float>(u);
      map_y(v, u) += static_cast<float>(v);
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
  //    (quantised) mean where enough of its dots are valid and agree with it. Branch-free: every
  //    tap of the window is visited, one without a valid dot adding an exact zero, so each sum is
  //    that of the window's dots in scan order; pixels go in blocks of kBlock whose sums stay in
  //    registers while the taps go by.
  const int h = c.window / 2;
  const int n = std::max(0, cols - 2 * h);  // filtered pixels per row: h .. cols - h - 1
  const int padded = cols + kBlock;          // room for the last block to read past the row
  cv::Mat1f dot_value(rows, padded, 0.0f), dot_valid(rows, padded, 0.0f), dot_any(rows, padded, 0.0f);
  {
    cv::Mat1f draw(rows, cols);
    rng.fill(draw, cv::RNG::UNIFORM, 0.0, 1.0);
    for (int v = 0; v < rows; ++v)
      for (int u = 0; u < cols; ++u) {
        if (!(draw(v, u) < c.dot_density)) continue;
        const float d = disparity(v, u);
        dot_any(v, u) = 1;
        if (std::isnan(d)) continue;
        dot_valid(v, u) = 1;
        dot_value(v, u) = d;
      }
  }
  struct Tap {
    int y, x;
    float w;
  };
  std::vector<Tap> taps;
  for (int y = -h; y <= h; ++y)
    for (int x = -h; x <= h; ++x) taps.push_back({y, x, 1.0f / (1.0f + static_cast<float>(x * x + y * y))});
  // The float t with (p < t) == (double(p) < agreement) for every float p.
  float agreement = static_cast<float>(c.agreement);
  if (static_cast<double>(agreement) < c.agreement) agreement = std::nextafter(agreement, 2 * agreement);
  cv::Mat1f filtered(rows, cols, nan);
#pragma omp parallel for schedule(static)
  for (int v = h; v < rows - h; ++v) {
    for (int i0 = 0; i0 < n; i0 += kBlock) {
      const int u0 = h + i0;  // first pixel of the block
      Lanes sum{}, wsum{}, n_dots{}, n_valid{};
      for (const Tap& t : taps) {
        const Lanes is_valid = load(&dot_valid(v + t.y, u0 + t.x));
        sum += t.w * load(&dot_value(v + t.y, u0 + t.x));
        wsum += t.w * is_valid;
        n_dots += load(&dot_any(v + t.y, u0 + t.x));
        n_valid += is_valid;
      }
      const Lanes mean = wsum > 0 ? sum / wsum : Lanes{};
      Lanes agree{};
      for (const Tap& t : taps) {
        const Lanes off = abs(load(&dot_value(v + t.y, u0 + t.x)) - mean) * t.w;
        agree += select(off < agreement, load(&dot_valid(v + t.y, u0 + t.x)));
      }
      for (int i = 0; i < kBlock && i0 + i < n; ++i) {
        const int u = u0 + i;
        if (std::isnan(disparity(v, u))) continue;
        if (n_dots[i] == 0 || n_valid[i] < c.min_dot_fraction * n_dots[i]) continue;
        if (agree[i] < c.min_dot_fraction * n_dots[i]) continue;
        filtered(v, u) = static_cast<float>(std::round(mean[i] / c.disparity_step) * c.disparity_step);
      }
    }
  }

  // 4. Back to depth, then banding in centimetres.
  cv::Mat1f band(rows, cols);
  rng.fill(band, cv::RNG::NORMAL, 0.0, 1.0 / 6.0);
  cv::Mat1f out(rows, cols, nan);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      const float d = filtered(v, u);
      if (std::isnan(d) || d <= 0) continue;
      const double z_cm = std::round(fb / d * 100.0);
      if (z_cm <= 0) continue;
      const double banded_cm = c.band_constant / std::round(c.band_constant / z_cm + band(v, u) + 0.5);
      const double z = banded_cm / 100.0;
      if (z >= c.min_range && z <= c.max_range) out(v, u) = static_cast<float>(z);
    }
  return out;
}

}  // namespace graspd::sim
