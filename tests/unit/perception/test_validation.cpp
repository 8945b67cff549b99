// Frame validation and conversion to metres (perception/depth_frame.hpp): a good frame passes and
// converts; each thing a client can get wrong is rejected with a message that names it.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "graspd/perception/depth_frame.hpp"

namespace graspd::perception {
namespace {

constexpr uint32_t kWidth = 64, kHeight = 48;
constexpr uint16_t kDepthMm = 600;

/// Owns the pixel buffers a DepthFrameView borrows.
class ValidationTest : public ::testing::Test {
 protected:
  /// 64x48 16UC1, 600 mm everywhere, K = [50 0 32; 0 50 24; 0 0 1], identity pose.
  DepthFrameView good_frame() {
    mm_.assign(static_cast<size_t>(kWidth) * kHeight, kDepthMm);
    DepthFrameView f;
    f.width = f.camera_width = kWidth;
    f.height = f.camera_height = kHeight;
    f.k = {50, 0, 32, 0, 50, 24, 0, 0, 1};
    f.T_base_camera = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    f.encoding = "16UC1";
    f.step = kWidth * 2;
    f.data = reinterpret_cast<const uint8_t*>(mm_.data());
    f.data_size = mm_.size() * sizeof(uint16_t);
    return f;
  }

  /// The same frame as 32FC1 metres, from `metres` (row-major, kWidth x kHeight).
  DepthFrameView float_frame(const std::vector<float>& metres) {
    m_ = metres;
    DepthFrameView f = good_frame();
    f.encoding = "32FC1";
    f.step = kWidth * 4;
    f.data = reinterpret_cast<const uint8_t*>(m_.data());
    f.data_size = m_.size() * sizeof(float);
    return f;
  }

  /// The error validate_frame gives for `f`; fails the test when the frame is accepted.
  std::string error_of(const DepthFrameView& f) {
    const auto r = validate_frame(f, config_);
    if (r) {
      ADD_FAILURE() << "frame was accepted";
      return {};
    }
    return r.error();
  }

  PerceptionConfig config_;
  std::vector<uint16_t> mm_;
  std::vector<float> m_;
};

bool mentions(const std::string& message, const std::string& part) { return message.find(part) != std::string::npos; }

// The reference frame validates: metres, the pinhole camera from K, the pose, no target.
TEST_F(ValidationTest, GoodFrameValidatesAndConvertsToMetres) {
  DepthFrameView f = good_frame();
  mm_[5 * kWidth + 7] = 0;  // one pixel without a reading
  const auto r = validate_frame(f, config_);
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->depth.cols, static_cast<int>(kWidth));
  ASSERT_EQ(r->depth.rows, static_cast<int>(kHeight));
  EXPECT_FLOAT_EQ(r->depth(0, 0), 0.6f);
  EXPECT_FLOAT_EQ(r->depth(kHeight - 1, kWidth - 1), 0.6f);
  EXPECT_TRUE(std::isnan(r->depth(5, 7)));  // 0 mm = no reading
  EXPECT_EQ(cv::countNonZero(r->depth == r->depth), static_cast<int>(kWidth * kHeight - 1));
  EXPECT_DOUBLE_EQ(r->camera.fx, 50);
  EXPECT_DOUBLE_EQ(r->camera.fy, 50);
  EXPECT_DOUBLE_EQ(r->camera.cx, 32);
  EXPECT_DOUBLE_EQ(r->camera.cy, 24);
  EXPECT_EQ(r->camera.width, static_cast<int>(kWidth));
  EXPECT_EQ(r->camera.height, static_cast<int>(kHeight));
  EXPECT_TRUE(r->T_base_camera.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(r->target.empty());
}

// A row stride with padding is honoured: the padding bytes are never read as pixels.
TEST_F(ValidationTest, PaddedStepIsHonoured) {
  const uint32_t step = kWidth * 2 + 8;
  std::vector<uint8_t> bytes(static_cast<size_t>(step) * kHeight, 0xff);  // padding = 65535 mm
  for (uint32_t r = 0; r < kHeight; ++r)
    for (uint32_t c = 0; c < kWidth; ++c) std::memcpy(&bytes[r * step + 2 * c], &kDepthMm, 2);
  DepthFrameView f = good_frame();
  f.step = step;
  f.data = bytes.data();
  f.data_size = bytes.size();
  const auto r = validate_frame(f, config_);
  ASSERT_TRUE(r) << r.error();
  EXPECT_FLOAT_EQ(r->depth(kHeight - 1, kWidth - 1), 0.6f);
  EXPECT_FLOAT_EQ(r->depth(1, 0), 0.6f);
}

// The pose is carried over, row-major.
TEST_F(ValidationTest, PoseIsCarriedOver) {
  DepthFrameView f = good_frame();
  // Camera looking down from 1 m: x_cam = x_base, z_cam = -z_base.
  f.T_base_camera = {1, 0, 0, 0.1, 0, -1, 0, 0.2, 0, 0, -1, 1.0, 0, 0, 0, 1};
  const auto r = validate_frame(f, config_);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->T_base_camera.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 1.0)));
  EXPECT_TRUE((r->T_base_camera.linear() * Eigen::Vector3d::UnitZ()).isApprox(-Eigen::Vector3d::UnitZ()));
}

TEST_F(ValidationTest, RejectsZeroSize) {
  DepthFrameView f = good_frame();
  f.width = f.camera_width = 0;
  f.step = 0;
  f.data_size = 0;
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "zero size")) << e;
}

TEST_F(ValidationTest, RejectsCameraSizeMismatch) {
  DepthFrameView f = good_frame();
  f.camera_width = 640;
  f.camera_height = 480;
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "camera model is 640x480")) << e;
  EXPECT_TRUE(mentions(e, "64x48")) << e;
}

TEST_F(ValidationTest, RejectsDataLengthMismatch) {
  DepthFrameView f = good_frame();
  f.data_size -= 2;  // one pixel short
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "data has")) << e;
  EXPECT_TRUE(mentions(e, std::to_string(f.data_size))) << e;
  EXPECT_TRUE(mentions(e, "step x height")) << e;
}

TEST_F(ValidationTest, RejectsStepTooSmall) {
  DepthFrameView f = good_frame();
  f.step = kWidth * 2 - 2;
  f.data_size = static_cast<size_t>(f.step) * kHeight;  // consistent length: only the step is wrong
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "step")) << e;
  EXPECT_TRUE(mentions(e, "smaller than width")) << e;
}

TEST_F(ValidationTest, RejectsUnknownEncoding) {
  DepthFrameView f = good_frame();
  f.encoding = "rgb8";
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "unknown encoding 'rgb8'")) << e;
}

TEST_F(ValidationTest, RejectsBigEndian) {
  DepthFrameView f = good_frame();
  f.is_bigendian = true;
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "big-endian")) << e;
}

TEST_F(ValidationTest, RejectsNaNInK) {
  DepthFrameView f = good_frame();
  f.k[2] = std::numeric_limits<double>::quiet_NaN();
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "K")) << e;
  EXPECT_TRUE(mentions(e, "NaN")) << e;
}

TEST_F(ValidationTest, RejectsNonPositiveFocalLength) {
  DepthFrameView f = good_frame();
  f.k[0] = 0;
  std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "focal length")) << e;
  f.k[0] = 50;
  f.k[4] = -50;
  e = error_of(f);
  EXPECT_TRUE(mentions(e, "focal length")) << e;
  EXPECT_TRUE(mentions(e, "fy=-50")) << e;
}

TEST_F(ValidationTest, RejectsScaledRotationInPose) {
  DepthFrameView f = good_frame();
  f.T_base_camera[0] = f.T_base_camera[5] = f.T_base_camera[10] = 2.0;
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "T_base_camera is not a rigid transform")) << e;
  EXPECT_TRUE(mentions(e, "orthonormal")) << e;
}

TEST_F(ValidationTest, RejectsNaNInPose) {
  DepthFrameView f = good_frame();
  f.T_base_camera[7] = std::numeric_limits<double>::quiet_NaN();
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "T_base_camera")) << e;
  EXPECT_TRUE(mentions(e, "NaN")) << e;
}

TEST_F(ValidationTest, RejectsFrameWithoutAnyReading) {
  DepthFrameView f = good_frame();
  std::fill(mm_.begin(), mm_.end(), 0);
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "no valid reading")) << e;
}

// 100000 px wide with a camera that agrees: rejected by size before the data is looked at.
TEST_F(ValidationTest, RejectsAbsurdDimensions) {
  DepthFrameView f = good_frame();
  f.width = f.camera_width = 100000;
  f.step = f.width * 2;
  f.data_size = static_cast<size_t>(f.step) * f.height;  // claims a consistent length
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "100000x48")) << e;
  EXPECT_TRUE(mentions(e, "outside the accepted range")) << e;
}

TEST_F(ValidationTest, RejectsNegativeMetres) {
  std::vector<float> metres(static_cast<size_t>(kWidth) * kHeight, 0.6f);
  metres[10] = -0.5f;
  metres[11] = -0.1f;
  const DepthFrameView f = float_frame(metres);
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "2 negative values")) << e;
}

TEST_F(ValidationTest, RejectsTargetBoxOutsideImage) {
  DepthFrameView f = good_frame();
  f.target_kind = 1;
  f.target_box = {50, 10, 20, 10};  // x + w = 70 > 64
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "target box [50, 10, 20, 10]")) << e;
  EXPECT_TRUE(mentions(e, "outside")) << e;
}

TEST_F(ValidationTest, RejectsTargetMaskOfWrongSize) {
  DepthFrameView f = good_frame();
  const std::vector<uint8_t> mask(static_cast<size_t>(kWidth) * (kHeight - 1), 255);
  f.target_kind = 2;
  f.target_mask = mask.data();
  f.target_mask_size = mask.size();
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "target mask has " + std::to_string(mask.size()) + " bytes")) << e;
}

// A box inside the image becomes a mask of exactly the box's pixels.
TEST_F(ValidationTest, TargetBoxBecomesMask) {
  DepthFrameView f = good_frame();
  f.target_kind = 1;
  f.target_box = {10, 5, 20, 8};
  const auto r = validate_frame(f, config_);
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->target.size(), cv::Size(kWidth, kHeight));
  EXPECT_EQ(cv::countNonZero(r->target), 20 * 8);
  EXPECT_EQ(r->target(5, 10), 255);
  EXPECT_EQ(r->target(12, 29), 255);
  EXPECT_EQ(r->target(4, 10), 0);
  EXPECT_EQ(r->target(5, 30), 0);
}

// NaN and +-Inf in 32FC1 are "no reading" (REP 117), not errors, as long as some pixel has a reading.
TEST_F(ValidationTest, FloatFrameWithNaNAndInfValidates) {
  std::vector<float> metres(static_cast<size_t>(kWidth) * kHeight, 0.75f);
  metres[0] = std::numeric_limits<float>::quiet_NaN();
  metres[1] = std::numeric_limits<float>::infinity();
  metres[2] = -std::numeric_limits<float>::infinity();
  metres[3] = 0.0f;
  const DepthFrameView f = float_frame(metres);
  const auto r = validate_frame(f, config_);
  ASSERT_TRUE(r) << r.error();
  for (int c = 0; c < 4; ++c) EXPECT_TRUE(std::isnan(r->depth(0, c))) << "column " << c;
  EXPECT_FLOAT_EQ(r->depth(0, 4), 0.75f);
  EXPECT_FLOAT_EQ(r->depth(kHeight - 1, kWidth - 1), 0.75f);
}

// A plumb_bob camera with small distortion is resampled into the same-size ideal camera.
TEST_F(ValidationTest, DistortedCameraValidatesWithSameSize) {
  DepthFrameView f = good_frame();
  f.distortion_model = "plumb_bob";
  f.d = {0.02, -0.01, 0.0, 0.0, 0.0};
  const auto r = validate_frame(f, config_);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->depth.size(), cv::Size(kWidth, kHeight));
  EXPECT_DOUBLE_EQ(r->camera.fx, 50);
  // Near the principal point distortion is negligible: the constant plane stays 0.6 m.
  EXPECT_FLOAT_EQ(r->depth(24, 32), 0.6f);
}

TEST_F(ValidationTest, RejectsUnknownDistortionModel) {
  DepthFrameView f = good_frame();
  f.distortion_model = "fisheye";
  f.d = {0.02, -0.01, 0.0, 0.0};
  const std::string e = error_of(f);
  EXPECT_TRUE(mentions(e, "fisheye")) << e;
}

// clip_depth_range: values outside [min, max] (and NaN) become NaN; the count of kept ones is returned.
TEST(ClipDepthRange, DropsOutOfRangeAndCountsValid) {
  cv::Mat1f depth(2, 3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  depth << 0.1f, 0.2f, 0.9f,  //
      1.5f, 1.6f, nan;
  const size_t valid = clip_depth_range(depth, 0.2, 1.5);
  EXPECT_EQ(valid, 3u);
  EXPECT_TRUE(std::isnan(depth(0, 0)));
  EXPECT_FLOAT_EQ(depth(0, 1), 0.2f);  // bounds are inclusive
  EXPECT_FLOAT_EQ(depth(0, 2), 0.9f);
  EXPECT_FLOAT_EQ(depth(1, 0), 1.5f);
  EXPECT_TRUE(std::isnan(depth(1, 1)));
  EXPECT_TRUE(std::isnan(depth(1, 2)));
}

TEST(ClipDepthRange, EmptyRangeDropsEverything) {
  cv::Mat1f depth(4, 4, 0.6f);
  EXPECT_EQ(clip_depth_range(depth, 1.0, 2.0), 0u);
  EXPECT_EQ(cv::countNonZero(depth == depth), 0);  // all NaN
}

}  // namespace
}  // namespace graspd::perception
