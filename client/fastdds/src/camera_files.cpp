#include "camera_files.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/quaternion.hpp>
#include <opencv2/imgcodecs.hpp>

namespace graspd::fastdds {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "depth travels little-endian (is_bigendian 0)");

namespace {

using nlohmann::json;

constexpr double kMillimetre = 0.001;

tl::expected<std::string, std::string> default_distortion_model(size_t coefficients) {
  switch (coefficients) {
    case 0:
      return std::string();
    case 5:
      return std::string("plumb_bob");
    case 8:
      return std::string("rational_polynomial");
    default:
      return tl::unexpected("D has " + std::to_string(coefficients) +
                            " coefficients; expected 0, 5 (plumb_bob) or 8 (rational_polynomial), "
                            "or name the model in \"distortion_model\"");
  }
}

}  // namespace

tl::expected<CameraFile, std::string> read_camera_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return tl::unexpected("cannot read camera file '" + path + "'");
  const auto bad = [&](const std::string& what) { return tl::unexpected("camera file '" + path + "': " + what); };
  try {
    json j;
    in >> j;
    CameraFile c;
    const int width = j.at("width").get<int>();
    const int height = j.at("height").get<int>();
    if (width <= 0 || height <= 0) return bad("width and height must be positive");
    c.width = static_cast<uint32_t>(width);
    c.height = static_cast<uint32_t>(height);
    const auto k = j.at("K").get<std::vector<double>>();
    if (k.size() != 9) return bad("K must have 9 values (row-major 3x3)");
    std::copy(k.begin(), k.end(), c.k.begin());
    if (j.contains("D")) c.d = j.at("D").get<std::vector<double>>();
    if (j.contains("distortion_model")) {
      c.distortion_model = j.at("distortion_model").get<std::string>();
    } else {
      auto model = default_distortion_model(c.d.size());
      if (!model) return bad(model.error());
      c.distortion_model = *model;
    }
    if (j.contains("depth_unit")) c.depth_unit = j.at("depth_unit").get<double>();
    if (!(c.depth_unit > 0)) return bad("depth_unit must be positive (metres per unit of a 16-bit image)");
    if (j.contains("T_base_camera")) {
      const auto T = j.at("T_base_camera").get<std::vector<std::vector<double>>>();
      if (T.size() != 4) return bad("T_base_camera must be 4x4");
      for (size_t r = 0; r < 4; ++r) {
        if (T[r].size() != 4) return bad("T_base_camera must be 4x4");
        for (size_t col = 0; col < 4; ++col) c.T_base_camera[r * 4 + col] = T[r][col];
      }
    }
    return c;
  } catch (const json::exception& e) {
    return bad(e.what());
  }
}

tl::expected<DepthImage, std::string> read_depth_file(const std::string& path, const CameraFile& camera) {
  cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (img.empty()) return tl::unexpected("cannot read depth image '" + path + "'");
  if (img.channels() != 1) {
    return tl::unexpected("depth image '" + path + "' has " + std::to_string(img.channels()) +
                          " channels; expected one (16-bit PNG in mm or 32-bit float TIFF in m)");
  }
  if (img.depth() != CV_16U && img.depth() != CV_32F) {
    return tl::unexpected("depth image '" + path + "' is neither 16-bit unsigned nor 32-bit float");
  }
  if (static_cast<uint32_t>(img.cols) != camera.width || static_cast<uint32_t>(img.rows) != camera.height) {
    return tl::unexpected("depth image '" + path + "' is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                          " but the camera is " + std::to_string(camera.width) + "x" + std::to_string(camera.height));
  }
  if (img.depth() == CV_16U && camera.depth_unit != kMillimetre) {
    // 16UC1 means millimetres on the wire: other units travel as metres.
    cv::Mat1f metres;
    img.convertTo(metres, CV_32F, camera.depth_unit);
    metres.setTo(std::numeric_limits<float>::quiet_NaN(), img == 0);
    img = metres;
  }
  DepthImage out;
  out.width = camera.width;
  out.height = camera.height;
  out.encoding = img.depth() == CV_16U ? "16UC1" : "32FC1";
  out.step = static_cast<uint32_t>(img.cols * img.elemSize());
  out.data.resize(static_cast<size_t>(out.step) * out.height);
  for (int r = 0; r < img.rows; ++r) std::memcpy(out.data.data() + r * out.step, img.ptr(r), out.step);
  return out;
}

tl::expected<RequestFiles, std::string> read_request_files(const std::string& camera_path,
                                                           const std::string& depth_path) {
  auto camera = read_camera_file(camera_path);
  if (!camera) return tl::unexpected(camera.error());
  auto depth = read_depth_file(depth_path, *camera);
  if (!depth) return tl::unexpected(depth.error());
  return RequestFiles{std::move(*camera), std::move(*depth)};
}

RigidTransform camera_pose(const CameraFile& camera) {
  const auto& T = camera.T_base_camera;
  const cv::Matx33d R(T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]);
  const cv::Quatd q = cv::Quatd::createFromRotMat(R).normalize();
  RigidTransform out;
  out.translation = {T[3], T[7], T[11]};
  out.rotation_xyzw = {q.x, q.y, q.z, q.w};
  return out;
}

}  // namespace graspd::fastdds
