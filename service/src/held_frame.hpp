#pragma once
/// @file
/// A DepthFrame the daemon keeps after the reader's sample is returned (FrameQueue): its own copy
/// of every string and sequence, and a sample that lends them.

#include <string>
#include <vector>

#include "graspd/common/wire.hpp"

namespace graspd::service {

class HeldFrame {
 public:
  explicit HeldFrame(const graspd_v1_DepthFrame& f)
      : frame_id_(wire::to_string(f.header.frame_id)),
        stream_id_(wire::to_string(f.stream_id)),
        distortion_model_(wire::to_string(f.camera.distortion_model)),
        encoding_(wire::to_string(f.encoding)),
        d_(wire::to_vector<double>(f.camera.d)),
        data_(wire::to_vector<uint8_t>(f.data)),
        mask_(wire::to_vector<uint8_t>(f.target.mask)),
        sample_(f) {}
  HeldFrame(HeldFrame&&) = default;
  HeldFrame& operator=(HeldFrame&&) = default;
  HeldFrame(const HeldFrame&) = delete;
  HeldFrame& operator=(const HeldFrame&) = delete;

  /// The frame as it arrived, lending this object's memory: valid while it lives unchanged.
  graspd_v1_DepthFrame sample() const {
    graspd_v1_DepthFrame s = sample_;
    s.header.frame_id = wire::lend(frame_id_);
    s.stream_id = wire::lend(stream_id_);
    s.camera.distortion_model = wire::lend(distortion_model_);
    s.encoding = wire::lend(encoding_);
    wire::lend(s.camera.d, d_);
    wire::lend(s.data, data_);
    wire::lend(s.target.mask, mask_);
    return s;
  }
  size_t bytes() const { return data_.size() + mask_.size(); }
  int32_t stamp_sec() const { return sample_.header.stamp.sec; }
  uint32_t stamp_nanosec() const { return sample_.header.stamp.nanosec; }

 private:
  std::string frame_id_, stream_id_, distortion_model_, encoding_;
  std::vector<double> d_;
  std::vector<uint8_t> data_, mask_;
  graspd_v1_DepthFrame sample_;  ///< the scalars; its pointers are the reader's and never used
};

}  // namespace graspd::service
