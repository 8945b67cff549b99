/// @file
/// What a ROS 2 camera driver and TF broadcasters send graspd's ROS 2 front end: the raw bytes
/// of a tf2_msgs/TFMessage on rt/tf_static and one on rt/tf, a sensor_msgs/CameraInfo and a
/// sensor_msgs/Image, deserialised by Cyclone with graspd's ROS 2 types, then taken by the front
/// end's frame assembler (the TF buffer, pairing, the pose lookup), converted to a DepthFrame and
/// validated by perception, as the daemon and its perception worker do. Input: parts.hpp's framing;
/// flags bit 0: a fixed camera pose from the configuration instead of TF; bit 1: the camera frame
/// named in the configuration instead of the image's frame_id.

#include <cstddef>
#include <cstdint>

#include "harness.hpp"
#include "cdr_sample.hpp"
#include "graspd/perception/frame_view.hpp"
#include "graspd/ros2/frame_assembler.hpp"
#include "parts.hpp"
#include "ros2.h"

using namespace graspd;

GRASPD_FUZZ_HARNESS(ros2_frame) {
  static fuzz::CdrSample<tf2_msgs_msg_dds__TFMessage_> tf(tf2_msgs_msg_dds__TFMessage__desc, "graspd_fuzz/tf");
  static fuzz::CdrSample<sensor_msgs_msg_dds__CameraInfo_> info(sensor_msgs_msg_dds__CameraInfo__desc,
                                                               "graspd_fuzz/camera_info");
  static fuzz::CdrSample<sensor_msgs_msg_dds__Image_> image(sensor_msgs_msg_dds__Image__desc, "graspd_fuzz/image");
  static const PerceptionConfig perception_config{};

  const auto in = fuzz::split_parts(data, size, 4);
  Ros2Config config;
  config.base_frame = "base_link";
  if (in.flags & 1) config.T_base_camera = {1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1};
  if (in.flags & 2) config.camera_frame = "camera_depth_optical_frame";
  ros2::FrameAssembler assembler(config);

  const auto t0 = ros2::FrameAssembler::Clock::now();
  if (const auto* m = tf.decode(in.parts[0].data, in.parts[0].size)) assembler.add_transforms(*m, true);
  if (const auto* m = tf.decode(in.parts[1].data, in.parts[1].size)) assembler.add_transforms(*m, false);
  if (const auto* m = info.decode(in.parts[2].data, in.parts[2].size)) {
    assembler.add_camera_info(ros2::CameraInfoMessage::copy_of(*m));
  }
  if (const auto* m = image.decode(in.parts[3].data, in.parts[3].size)) {
    (void)assembler.add_image(ros2::ImageMessage::copy_of(*m), t0);
  }
  std::vector<ros2::FrameAssembler::Ready> ready;
  std::vector<ros2::FrameAssembler::Rejected> rejected;
  assembler.poll(t0, ready, rejected);
  // Past ros2.wait_s: whatever still waits is rejected.
  assembler.poll(t0 + std::chrono::seconds(60), ready, rejected);
  for (auto& r : ready) {
    auto frame = ros2::to_depth_frame(std::move(r.image), r.info, r.T_base_camera, 1, "fuzz");
    if (!frame) continue;
    const graspd_v1_DepthFrame sample = frame->sample();
    if (perception::validate_frame(perception::view_of(sample), perception_config)) ++fuzz::accepted;
  }
  return 0;
}
