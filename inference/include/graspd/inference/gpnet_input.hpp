#pragma once
/// @file
/// What GP-net+ sees and what it says, in one place for the trainer (graspd-train) and the runtime
/// proposer (gpnet_proposer.hpp), so that the two cannot drift apart. No DDS, no libtorch, no
/// OpenCV DNN: OpenCV core only.
///
/// Input: two planes at the image's full size, row-major, channel first:
///   0  depth scaled to [0, 1] over the depth range, (z - min_depth) / (max_depth - min_depth),
///      0 where there is no reading or it is out of range;
///   1  1 where the depth is a reading in range, 0 elsewhere.
/// Output: one blob "head" at 1/stride of the input size, six channels (GpnetHead); the stride is
/// the model's (metadata graspd.output_stride: 4, or 8 for a network that first averages the input
/// over 2x2 pixels and has no decoder level at its stem). What it says about a pixel of the image is the head upsampled to the full size
/// (bilinear, half-pixel centres, as the trainer upsamples it before its loss), read through:
///   quality   sigmoid of channel 0, the confidence that this pixel is the visible contact of a
///             good grasp;
///   rotation  channels 1-4 normalised, the grasp frame in the camera frame as a quaternion w, x, y, z;
///   width     sigmoid of channel 5, the opening as a share of the gripper's max_opening.
/// The network stops at its head because upsampling and squashing every channel of every pixel
/// took 20 of its 45 ms at 640x480 (docs/benchmarks.md); a proposer needs the quality of every
/// pixel but the rotation and width of a few.

#include <array>
#include <vector>

#include <cmath>

#include <opencv2/core.hpp>

namespace graspd::inference {

inline constexpr int kGpnetInputChannels = 2;
/// The network halves the image four times: sizes must be multiples of this (times its input
/// pooling: a model's graspd.size_multiple says).
inline constexpr int kGpnetSizeMultiple = 16;
/// The head of a network without input pooling is at 1/kGpnetOutputStride of the input size;
/// pooling the input 2x2 makes it 1/8, unless a decoder level at the stem brings it back to 1/4.
inline constexpr int kGpnetOutputStride = 4;
/// Quality logit, quaternion (w, x, y, z, unnormalised), width logit.
inline constexpr int kGpnetHeadChannels = 6;
/// The quaternion is divided by sqrt(|q|^2 + kGpnetRotationEpsilon).
inline constexpr float kGpnetRotationEpsilon = 1e-6f;
/// graspd.format_version of the models this build writes (1: full-size outputs, 2: the head at
/// 1/4, 3: the head's stride in graspd.output_stride). It reads 2 and 3.
inline constexpr int kGpnetFormatVersion = 3;

struct GpnetInputConfig {
  double min_depth = 0.2;  ///< m (thesis: 0.2)
  double max_depth = 1.5;  ///< m (thesis: 1.5)
};

/// Whether a depth value is a reading the network uses.
inline bool gpnet_valid_depth(float z, const GpnetInputConfig& c) {
  return z >= c.min_depth && z <= c.max_depth;  // false for NaN
}

/// Writes the two input planes of `depth` (metres, NaN = no reading) to out[0 .. 2 * rows * cols).
void prepare_gpnet_input(const cv::Mat1f& depth, const GpnetInputConfig& config, float* out);
/// The same into a new buffer.
std::vector<float> prepare_gpnet_input(const cv::Mat1f& depth, const GpnetInputConfig& config);

inline float gpnet_sigmoid(float logit) { return 1.0f / (1.0f + std::exp(-logit)); }

/// A view of the network's head for an input of rows x cols pixels: kGpnetHeadChannels planes of
/// (rows / stride) x (cols / stride), channel first, row-major.
class GpnetHead {
 public:
  GpnetHead(const float* data, int input_rows, int input_cols, int stride = kGpnetOutputStride);

  /// Channel 0 upsampled to the input size: the quality logit of every pixel.
  cv::Mat1f quality_logits() const;
  /// The same into `out` (reallocated only when its size differs).
  void quality_logits(cv::Mat1f& out) const;

  struct Pixel {
    float quality;                  ///< sigmoid
    std::array<float, 4> rotation;  ///< unit quaternion w, x, y, z (zero if the network gave ~0)
    float width;                    ///< sigmoid, share of max_opening
  };
  /// Everything the head says about input pixel (u, v), as the upsampled head would.
  Pixel at(int u, int v) const;

 private:
  const float* data_;
  int stride_;
  int rows_, cols_;  ///< of the head
};

}  // namespace graspd::inference
