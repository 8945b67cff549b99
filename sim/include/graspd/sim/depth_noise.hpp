#pragma once
/// @file
/// The structured-light depth noise the thesis adds to every simulated image (Handa et al. 2014,
/// Barron & Malik 2013): pixel-position jitter, disparity quantisation, a dot-pattern filter that
/// removes depth at silhouettes and grazing angles, and depth banding.

#include <cstdint>

#include <opencv2/core.hpp>

namespace graspd::sim {

struct DepthNoiseConfig {
  double baseline = 0.075;          ///< m, projector-camera baseline
  double jitter_sigma_px = 0.5;     ///< sampling-position shift, px (u and v)
  double disparity_step = 0.125;    ///< disparity quantisation, px (1/8)
  int window = 9;                   ///< dot-pattern filter window, px
  double dot_density = 0.2;         ///< fraction of pixels that carry a dot
  double min_dot_fraction = 0.5;    ///< of the window's dots that must be valid and agree
  double agreement = 0.1;           ///< disparity, px: a dot agrees with the window mean within this
  double band_constant = 35130.0;   ///< depth banding constant (cm)
  double min_range = 0.2;           ///< m, sensor range
  double max_range = 3.0;

  bool validate() const;
};

/// Applies the noise model to depth (metres, NaN = none) for a camera of focal length fx;
/// deterministic for a seed.
cv::Mat1f add_depth_noise(const cv::Mat1f& depth, double fx, const DepthNoiseConfig& config, uint64_t seed);

}  // namespace graspd::sim
