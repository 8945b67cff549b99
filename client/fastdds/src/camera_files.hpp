#pragma once
/// @file
/// The files a user hands the client, as graspctl reads them (README.md "Using the service"): the depth image and the
/// camera JSON. Read here again, without graspd's libraries, from their documented format.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <tl/expected.hpp>

namespace graspd::fastdds {

/// The camera JSON: {"width", "height", "K": [9, row-major], "D": [...], "distortion_model",
/// "depth_unit", "T_base_camera": 4x4}. D, distortion_model, depth_unit and T_base_camera are optional.
struct CameraFile {
  uint32_t width = 0, height = 0;
  std::array<double, 9> k{};
  std::vector<double> d;
  /// As given, else from the number of coefficients: "" (none), "plumb_bob" (5), "rational_polynomial" (8).
  std::string distortion_model;
  double depth_unit = 0.001;  ///< metres per unit of a 16-bit image
  /// The camera optical frame in the robot base frame (maps camera points into the base), row-major.
  std::array<double, 16> T_base_camera{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

/// A depth image as graspd and ROS 2 put it on the wire: "16UC1" millimetres or "32FC1" metres
/// (0 or NaN = no reading), little-endian, rows packed.
struct DepthImage {
  uint32_t width = 0, height = 0;
  std::string encoding;
  uint32_t step = 0;  ///< bytes per row
  std::vector<uint8_t> data;
};

/// A rigid transform as ROS 2 writes it: translation and unit quaternion (x, y, z, w).
struct RigidTransform {
  std::array<double, 3> translation{};
  std::array<double, 4> rotation_xyzw{0, 0, 0, 1};
};

/// Reads and checks the camera JSON; the error says what to fix.
tl::expected<CameraFile, std::string> read_camera_file(const std::string& path);

/// Reads a 16-bit PNG (units of camera.depth_unit) or a 32-bit float TIFF (metres) of the camera's
/// size. A 16-bit image whose unit is not the millimetre travels as 32FC1 metres.
tl::expected<DepthImage, std::string> read_depth_file(const std::string& path, const CameraFile& camera);

/// The two files of one request, read and checked together.
struct RequestFiles {
  CameraFile camera;
  DepthImage depth;
};
/// read_camera_file, then read_depth_file against that camera; the first error.
tl::expected<RequestFiles, std::string> read_request_files(const std::string& camera_path,
                                                           const std::string& depth_path);

/// T_base_camera as translation + quaternion: the pose of the camera frame in the base frame.
RigidTransform camera_pose(const CameraFile& camera);

}  // namespace graspd::fastdds
