#include "graspd/ros2/frame_assembler.hpp"

#include <cmath>

#include <fmt/format.h>

#include "graspd/common/geometry.hpp"

namespace graspd::ros2 {
namespace {

// Enough for a camera_info stream at 30 Hz over the default wait, and a few images behind the
// pipeline; the oldest waiting image is given up when more arrive (it is rejected, not lost).
constexpr size_t kInfosKept = 32;
constexpr size_t kMaxWaiting = 32;

}  // namespace

FrameAssembler::FrameAssembler(const Ros2Config& config) : config_(config), transforms_(config.tf_cache_s) {
  if (!config.T_base_camera.empty()) fixed_T_base_camera_ = isometry_from_row_major(config.T_base_camera.data());
}

std::optional<FrameAssembler::Rejected> FrameAssembler::add_image(ImageMessage image, Clock::time_point now) {
  if (auto ok = check_encoding(image); !ok) return Rejected{image.stamp, image.frame_id, ok.error()};
  waiting_.push_back({std::move(image), now});
  return std::nullopt;
}

void FrameAssembler::add_camera_info(CameraInfoMessage info) {
  infos_.push_back(std::move(info));
  while (infos_.size() > kInfosKept) infos_.pop_front();
}

size_t FrameAssembler::add_transforms(const tf2_msgs_msg_dds__TFMessage_& message, bool is_static) {
  return transforms_.add(message, is_static);
}

tl::expected<FrameAssembler::Resolved, InputError> FrameAssembler::resolve(const ImageMessage& image) const {
  const CameraInfoMessage* info = nullptr;
  double best = config_.pair_tolerance_s;
  for (const auto& candidate : infos_) {
    const double dt = std::abs(candidate.stamp.seconds() - image.stamp.seconds());
    if (dt <= best) {
      best = dt;
      info = &candidate;
    }
  }
  if (!info) {
    std::string seen = infos_.empty() ? std::string("none received yet")
                                      : fmt::format("the latest is at {:.6f} s", infos_.back().stamp.seconds());
    return tl::unexpected(InputError{
        InputProblem::NoCameraInfo,
        fmt::format("no camera_info within {} s of the image ({:.6f} s; {}) after {} s (ros2.pair_tolerance_s, "
                    "ros2.wait_s)",
                    config_.pair_tolerance_s, image.stamp.seconds(), seen, config_.wait_s)});
  }
  if (fixed_T_base_camera_) return Resolved{info, *fixed_T_base_camera_};
  const std::string camera_frame = config_.camera_frame.empty() ? image.frame_id : config_.camera_frame;
  if (camera_frame.empty()) {
    return tl::unexpected(InputError{InputProblem::NoTransform,
                                     "the image has no header.frame_id and ros2.camera_frame is not set"});
  }
  auto T = transforms_.lookup(config_.base_frame, camera_frame, image.stamp.seconds(), config_.tf_tolerance_s);
  if (!T) {
    return tl::unexpected(InputError{InputProblem::NoTransform,
                                     fmt::format("no transform {} <- {} at {:.6f} s: {}", config_.base_frame,
                                                 camera_frame, image.stamp.seconds(), T.error())});
  }
  return Resolved{info, *T};
}

void FrameAssembler::poll(Clock::time_point now, std::vector<Ready>& ready, std::vector<Rejected>& rejected) {
  const auto wait = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.wait_s));
  std::deque<Waiting> still;
  for (auto& w : waiting_) {
    auto resolved = resolve(w.image);
    if (resolved) {
      ready.push_back({std::move(w.image), *resolved->info, resolved->T_base_camera});
    } else if (now - w.arrived >= wait) {
      rejected.push_back({w.image.stamp, w.image.frame_id, resolved.error()});
    } else {
      still.push_back(std::move(w));
    }
  }
  while (still.size() > kMaxWaiting) {
    auto why = resolve(still.front().image);
    rejected.push_back({still.front().image.stamp, still.front().image.frame_id, why.error()});
    still.pop_front();
  }
  waiting_ = std::move(still);
}

}  // namespace graspd::ros2
