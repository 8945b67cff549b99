#pragma once
/// @file
/// The files a user hands graspctl (README.md "Using the service"): depth images and the camera JSON, and the result
/// JSON and overlay image it writes back.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>
#include <tl/expected.hpp>

#include "graspd/formats/frame.hpp"
#include "graspd/formats/result.hpp"
#include "graspd/formats/status.hpp"

namespace octomap {
class OcTree;
}

namespace graspd::formats {

/// Reads a 16-bit PNG (millimetres, CV_16UC1) or a 32-bit float TIFF (metres, CV_32FC1).
tl::expected<cv::Mat, std::string> read_depth_image(const std::string& path);

/// Creates the output folder `dir` and its parents where missing (every --out and --report of the
/// tools); an error naming the folder and the reason when it cannot.
tl::expected<void, std::string> make_output_dir(const std::string& dir);
/// The same for the folder a file is about to be written into (--json FILE, --overlay FILE).
tl::expected<void, std::string> make_parent_dir(const std::string& file);
/// Depth in metres (NaN = no reading) as 16UC1 millimetres, the way a camera driver sends it
/// (0 = no reading; beyond 65.535 m saturates).
cv::Mat1w depth_to_millimetres(const cv::Mat1f& depth_m);
/// Writes depth as a 16-bit PNG in millimetres (0 = no reading).
bool write_depth_png(const std::string& path, const cv::Mat1f& depth_m);

/// Reads the camera JSON: {"width", "height", "K": [9], "D": [...], "depth_unit", "T_base_camera": 4x4}.
tl::expected<CameraInfo, std::string> read_camera_file(const std::string& path);
/// The camera JSON of a camera.
nlohmann::json camera_to_json(const CameraInfo& camera);

/// graspctl's result JSON (quaternions [w, x, y, z]).
nlohmann::json result_to_json(const Result& result);
/// The status as JSON.
nlohmann::json status_to_json(const StatusInfo& status);

/// An OctoMap from its binary (.bt) bytes, as graspctl map save writes them (Client::map).
tl::expected<std::unique_ptr<octomap::OcTree>, std::string> read_octree(const std::vector<uint8_t>& bt);

/// Depth in metres as CV_32FC1 (NaN = no reading) from a 16UC1 or 32FC1 image.
cv::Mat1f depth_in_metres(const cv::Mat& depth, double depth_unit);

}  // namespace graspd::formats
