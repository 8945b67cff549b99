#pragma once
/// @file
/// Turns the ROS 2 camera streams into graspd requests: pairs each depth image with the
/// camera_info of its stamp, looks up the camera pose in TF at that stamp (or takes the fixed one
/// from config), and reports every image it cannot serve with the reason. No DDS in here: the
/// daemon's ROS 2 front end feeds it what its readers took.

#include <chrono>
#include <deque>
#include <optional>
#include <vector>

#include "graspd/ros2/config.hpp"
#include "graspd/ros2/messages.hpp"
#include "graspd/ros2/transform_buffer.hpp"

namespace graspd::ros2 {

class FrameAssembler {
 public:
  using Clock = std::chrono::steady_clock;

  /// An image with everything it needs: its camera_info and the camera pose in the base frame.
  struct Ready {
    ImageMessage image;
    CameraInfoMessage info;
    Eigen::Isometry3d T_base_camera;
  };
  /// An image that cannot be served.
  struct Rejected {
    Stamp stamp;
    std::string frame_id;
    InputError error;
  };

  explicit FrameAssembler(const Ros2Config& config);

  /// An image arrived. One with an encoding graspd does not take is rejected at once.
  std::optional<Rejected> add_image(ImageMessage image, Clock::time_point now);
  void add_camera_info(CameraInfoMessage info);
  /// Transforms arrived (rt/tf or rt/tf_static); returns how many were taken.
  size_t add_transforms(const tf2_msgs_msg_dds__TFMessage_& message, bool is_static);

  /// Every waiting image that can be served now goes to `ready` (oldest first); every one that
  /// waited longer than ros2.wait_s for its camera_info or transform goes to `rejected`.
  void poll(Clock::time_point now, std::vector<Ready>& ready, std::vector<Rejected>& rejected);

  /// Images waiting for their camera_info or transform.
  size_t waiting() const { return waiting_.size(); }

 private:
  struct Waiting {
    ImageMessage image;
    Clock::time_point arrived;
  };
  /// What an image needs besides itself.
  struct Resolved {
    const CameraInfoMessage* info;
    Eigen::Isometry3d T_base_camera;
  };
  /// Its camera_info and pose, or why not (yet).
  tl::expected<Resolved, InputError> resolve(const ImageMessage& image) const;

  const Ros2Config& config_;
  std::optional<Eigen::Isometry3d> fixed_T_base_camera_;
  TransformBuffer transforms_;
  std::deque<CameraInfoMessage> infos_;  // the most recent ones, by arrival
  std::deque<Waiting> waiting_;
};

}  // namespace graspd::ros2
