#pragma once
/// @file
/// What one depth frame saw through. Along each pixel's line of sight the camera saw free space up
/// to what it measured there, and nothing behind it; where a pixel has no reading it saw nothing.
/// SightLines keeps that per block of pixels, as the nearest reading in the block (none where any
/// pixel of it has none): a point that projects into the block and lies nearer the camera than
/// that reading was seen free. Taking the block's nearest reading makes the answer err one way
/// only: a point in front of every pixel's surface of its block may be called unseen, a point
/// behind one is never called seen.
///
/// Readings beyond perception's depth range count here (the camera saw through everything in front
/// of them); perception drops them only as surfaces.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "graspd/common/geometry.hpp"

namespace graspd {

class SightLines {
 public:
  SightLines() = default;
  /// From a depth image in metres (row-major, width x height of `camera`; NaN, 0 or less: no
  /// reading) seen by `camera` at T_base_camera, in blocks of `block` x `block` pixels. A block
  /// with a pixel without a reading takes the nearest reading of the blocks within `fill_px`
  /// pixels of it (rounded up to whole blocks, in rows and columns) that have one; with none, or
  /// `fill_px` 0, it has none, or, with `see_through_wide_holes`, it saw through to kFar.
  SightLines(const float* depth, const PinholeCamera& camera, const Eigen::Isometry3d& T_base_camera, int block,
             int fill_px = 0, bool see_through_wide_holes = false);

  /// m: how far a line seen through was seen (the farthest the wire's millimetres carry).
  static constexpr float kFar = 65.535f;
  /// From its parts as nearest() and the accessors give them (off the wire). Wrong sizes give an
  /// empty SightLines, which sees nothing.
  SightLines(std::vector<float> nearest, int block, const PinholeCamera& camera, const Eigen::Isometry3d& T_base_camera);

  /// Whether a base-frame point lies in front of what the frame measured along its line of sight.
  bool seen_free(const Eigen::Vector3d& p_base) const;

  bool empty() const { return nearest_.empty(); }
  /// Per block, row-major (columns() x rows()): the nearest reading in metres, 0 where the block
  /// has a pixel without one.
  const std::vector<float>& nearest() const { return nearest_; }
  int block() const { return block_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  const PinholeCamera& camera() const { return camera_; }
  const Eigen::Isometry3d& T_base_camera() const { return T_base_camera_; }

  /// nearest() in whole millimetres (rounded down, at most 65.535 m), as the wire carries it; and
  /// back.
  std::vector<uint16_t> nearest_mm() const;
  static std::vector<float> from_mm(const std::vector<uint16_t>& mm);

  /// Blocks of an image `size` pixels wide cut into `block`-pixel blocks (the last one partial).
  static int blocks(int size, int block) { return (size + block - 1) / block; }

 private:
  std::vector<float> nearest_;
  int block_ = 1, columns_ = 0, rows_ = 0;
  PinholeCamera camera_;
  Eigen::Isometry3d T_base_camera_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_camera_base_ = Eigen::Isometry3d::Identity();
};

}  // namespace graspd
