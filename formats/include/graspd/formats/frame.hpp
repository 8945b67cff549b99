#pragma once
/// @file
/// A depth frame as a user sends it to graspd: the depth image, its camera and its pose in the
/// base frame, and what it asks for (a target, a stream).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "graspd/common/geometry.hpp"

namespace graspd::formats {

/// The camera of a frame (the camera file of README.md "Using the service").
struct CameraInfo {
  int width = 0, height = 0;
  std::array<double, 9> k{};
  std::vector<double> d;
  std::string distortion_model = "plumb_bob";
  double depth_unit = 0.001;  ///< metres per unit of a 16-bit image
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
};

/// The camera of a frame from a pinhole model (no distortion) and its pose in the base frame.
CameraInfo camera_info(const PinholeCamera& camera, const Eigen::Isometry3d& T_base_camera);

/// One frame to send. depth is CV_16UC1 (millimetres) or CV_32FC1 (metres).
struct DepthRequest {
  cv::Mat depth;
  CameraInfo camera;
  std::optional<cv::Rect> target_box;
  cv::Mat1b target_mask;  ///< empty = none; else non-zero = target
  std::string stream_id;
  std::string frame_id = "camera_optical_frame";
};

}  // namespace graspd::formats
