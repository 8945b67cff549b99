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
/// Output (what the network's three outputs mean), per pixel, full size:
///   quality   sigmoid, the confidence that this pixel is the visible contact of a good grasp;
///   rotation  the grasp frame in the camera frame as a quaternion w, x, y, z (normalised by the
///             network; normalise again after reading it);
///   width     sigmoid, the opening as a share of the gripper's max_opening.

#include <vector>

#include <opencv2/core.hpp>

namespace graspd::inference {

inline constexpr int kGpnetInputChannels = 2;
/// The network halves the image four times: sizes must be multiples of this.
inline constexpr int kGpnetSizeMultiple = 16;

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

}  // namespace graspd::inference
