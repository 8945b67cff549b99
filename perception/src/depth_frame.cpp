#include "graspd/perception/depth_frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace graspd::perception {
namespace {

using Unexpected = tl::unexpected<std::string>;

template <class... Parts>
Unexpected fail(const Parts&... parts) {
  std::ostringstream s;
  (s << ... << parts);
  return Unexpected(s.str());
}

bool all_finite(const double* v, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

}  // namespace

size_t clip_depth_range(cv::Mat1f& depth, double min_depth, double max_depth) {
  size_t valid = 0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float lo = static_cast<float>(min_depth), hi = static_cast<float>(max_depth);
  for (int r = 0; r < depth.rows; ++r) {
    float* row = depth.ptr<float>(r);
    for (int c = 0; c < depth.cols; ++c) {
      if (row[c] >= lo && row[c] <= hi) {
        ++valid;
      } else {
        row[c] = nan;  // also turns NaN comparisons (false) into NaN
      }
    }
  }
  return valid;
}

tl::expected<ValidFrame, std::string> validate_frame(const DepthFrameView& f, const PerceptionConfig& config) {
  // Dimensions.
  if (f.width == 0 || f.height == 0) return fail("image has zero size (", f.width, "x", f.height, ")");
  const auto min_dim = static_cast<uint32_t>(config.min_image_dimension);
  const auto max_dim = static_cast<uint32_t>(config.max_image_dimension);
  if (f.width < min_dim || f.height < min_dim || f.width > max_dim || f.height > max_dim) {
    return fail("image size ", f.width, "x", f.height, " is outside the accepted range [", min_dim,
                ", ", max_dim, "] px");
  }
  if (f.camera_width != f.width || f.camera_height != f.height) {
    return fail("camera model is ", f.camera_width, "x", f.camera_height, " but the image is ", f.width,
                "x", f.height);
  }

  // Encoding, step, data length.
  size_t bytes_per_pixel = 0;
  if (f.encoding == "16UC1" || f.encoding == "mono16") {
    bytes_per_pixel = 2;
  } else if (f.encoding == "32FC1") {
    bytes_per_pixel = 4;
  } else {
    return fail("unknown encoding '", f.encoding, "' (expected 16UC1 in millimetres or 32FC1 in metres)");
  }
  if (f.is_bigendian) return fail("big-endian depth data is not supported (is_bigendian must be 0)");
  const size_t min_step = static_cast<size_t>(f.width) * bytes_per_pixel;
  if (f.step < min_step) {
    return fail("step ", f.step, " is smaller than width x ", bytes_per_pixel, " bytes (", min_step, ")");
  }
  if (f.step % bytes_per_pixel != 0) return fail("step ", f.step, " is not a multiple of the pixel size");
  const size_t expected_size = static_cast<size_t>(f.step) * f.height;
  if (f.data_size != expected_size || f.data == nullptr) {
    return fail("data has ", f.data_size, " bytes but step x height = ", expected_size);
  }

  // Camera model.
  if (!all_finite(f.k.data(), 9)) return fail("camera K contains NaN or infinite values");
  if (!f.d.empty() && !all_finite(f.d.data(), f.d.size())) {
    return fail("camera distortion contains NaN or infinite values");
  }
  if (f.k[0] <= 0 || f.k[4] <= 0) return fail("camera focal lengths must be > 0 (fx=", f.k[0], ", fy=", f.k[4], ")");
  if (f.k[3] != 0 || f.k[6] != 0 || f.k[7] != 0 || f.k[8] != 1) {
    return fail("camera K must be [fx s cx; 0 fy cy; 0 0 1]");
  }
  if (f.k[2] < 0 || f.k[2] > f.width || f.k[5] < 0 || f.k[5] > f.height) {
    return fail("principal point (", f.k[2], ", ", f.k[5], ") lies outside the image");
  }
  if (f.k[1] != 0) return fail("camera K with skew is not supported");
  const bool distorted = std::any_of(f.d.begin(), f.d.end(), [](double v) { return v != 0.0; });
  if (distorted && !(f.distortion_model == "plumb_bob" || f.distortion_model == "rational_polynomial")) {
    return fail("unsupported distortion model '", f.distortion_model, "' (plumb_bob or rational_polynomial)");
  }
  if (distorted && f.d.size() != 5 && f.d.size() != 8) {
    return fail("distortion needs 5 (plumb_bob) or 8 (rational_polynomial) coefficients, got ", f.d.size());
  }

  // Pose.
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = f.T_base_camera[4 * r + c];
  if (auto why = rigid_transform_error(T)) return fail("T_base_camera is not a rigid transform: ", *why);

  // Target.
  cv::Mat1b target;
  if (f.target_kind == 1) {
    const auto& b = f.target_box;
    if (b[2] == 0 || b[3] == 0 || static_cast<uint64_t>(b[0]) + b[2] > f.width ||
        static_cast<uint64_t>(b[1]) + b[3] > f.height) {
      return fail("target box [", b[0], ", ", b[1], ", ", b[2], ", ", b[3], "] is empty or outside the ",
                  f.width, "x", f.height, " image");
    }
    target = cv::Mat1b::zeros(static_cast<int>(f.height), static_cast<int>(f.width));
    target(cv::Rect(static_cast<int>(b[0]), static_cast<int>(b[1]), static_cast<int>(b[2]), static_cast<int>(b[3])))
        .setTo(255);
  } else if (f.target_kind == 2) {
    if (f.target_mask_size != static_cast<size_t>(f.width) * f.height || f.target_mask == nullptr) {
      return fail("target mask has ", f.target_mask_size, " bytes, expected width x height = ",
                  static_cast<size_t>(f.width) * f.height);
    }
    target = cv::Mat1b(static_cast<int>(f.height), static_cast<int>(f.width)).clone();
    std::memcpy(target.data, f.target_mask, f.target_mask_size);
    if (cv::countNonZero(target) == 0) return fail("target mask selects no pixel");
  } else if (f.target_kind != 0) {
    return fail("unknown target kind ", f.target_kind);
  }

  // Depth to metres. NaN and +-Inf are "no reading" (REP 117); negative finite values are invalid.
  ValidFrame out;
  out.depth.create(static_cast<int>(f.height), static_cast<int>(f.width));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  size_t negative = 0, readings = 0;
  for (uint32_t r = 0; r < f.height; ++r) {
    const uint8_t* src = f.data + static_cast<size_t>(r) * f.step;
    float* dst = out.depth.ptr<float>(static_cast<int>(r));
    if (bytes_per_pixel == 2) {
      for (uint32_t c = 0; c < f.width; ++c) {
        uint16_t mm;
        std::memcpy(&mm, src + 2 * c, 2);
        dst[c] = mm == 0 ? nan : static_cast<float>(mm) * 0.001f;
        readings += mm != 0;
      }
    } else {
      for (uint32_t c = 0; c < f.width; ++c) {
        float m;
        std::memcpy(&m, src + 4 * c, 4);
        if (!std::isfinite(m) || m == 0.0f) {
          dst[c] = nan;
        } else if (m < 0.0f) {
          ++negative;
          dst[c] = nan;
        } else {
          dst[c] = m;
          ++readings;
        }
      }
    }
  }
  if (negative > 0) return fail("depth has ", negative, " negative values (32FC1 must be metres >= 0)");
  if (readings == 0) return fail("depth has no valid reading (every pixel is 0, NaN or Inf)");

  out.camera = PinholeCamera::from_k(static_cast<int>(f.width), static_cast<int>(f.height), f.k.data());
  out.T_base_camera = isometry_from_row_major(f.T_base_camera.data());
  out.target = target;

  if (distorted) {
    // Resample into the ideal pinhole camera with the same K (nearest: never blend depths).
    const cv::Matx33d K(f.k.data());
    cv::Mat map1, map2;
    cv::initUndistortRectifyMap(K, f.d, cv::noArray(), K, out.depth.size(), CV_32FC1, map1, map2);
    cv::Mat1f rectified;
    cv::remap(out.depth, rectified, map1, map2, cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(nan));
    out.depth = rectified;
    if (!out.target.empty()) {
      cv::Mat1b t;
      cv::remap(out.target, t, map1, map2, cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
      out.target = t;
    }
  }
  return out;
}

}  // namespace graspd::perception
