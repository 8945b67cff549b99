#pragma once
/// @file
/// Validation and conversion of incoming depth frames (no DDS here: the process adapts the wire
/// type to DepthFrameView, so tests and benchmarks call these directly).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <tl/expected.hpp>

#include "graspd/common/geometry.hpp"
#include "graspd/perception/config.hpp"

namespace graspd::perception {

/// A borrowed view of one incoming frame, exactly as the client sent it.
struct DepthFrameView {
  uint32_t width = 0, height = 0;        ///< image size
  uint32_t camera_width = 0, camera_height = 0;  ///< size the camera model claims
  std::array<double, 9> k{};             ///< row-major K
  std::vector<double> d;                 ///< distortion (plumb_bob: k1 k2 p1 p2 k3)
  std::string distortion_model;
  std::array<double, 16> T_base_camera{};  ///< row-major 4x4
  std::string encoding;                  ///< "16UC1" or "32FC1"
  bool is_bigendian = false;
  uint32_t step = 0;
  const uint8_t* data = nullptr;
  size_t data_size = 0;
  /// Target: kind 0 none, 1 box, 2 mask (as in the IDL).
  int target_kind = 0;
  std::array<uint32_t, 4> target_box{};  ///< x, y, width, height
  const uint8_t* target_mask = nullptr;
  size_t target_mask_size = 0;
};

/// A frame that passed validation: depth in metres (NaN = no reading), an ideal pinhole camera,
/// the camera pose, and the target as a mask (empty = whole image).
struct ValidFrame {
  cv::Mat1f depth;
  PinholeCamera camera;
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
  cv::Mat1b target;
};

/// Checks everything a client can get wrong and converts the frame to metres; the error says what
/// to fix. Distortion, when present, is removed (nearest-neighbour remap into the same K).
tl::expected<ValidFrame, std::string> validate_frame(const DepthFrameView& frame,
                                                     const PerceptionConfig& config);

/// Drops readings outside [min_depth, max_depth] (sets them to NaN); returns the valid count.
size_t clip_depth_range(cv::Mat1f& depth, double min_depth, double max_depth);

}  // namespace graspd::perception
