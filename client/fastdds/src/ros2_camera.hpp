#pragma once
/// @file
/// `ros2`: plays a ROS 2 depth camera on the wire the way rmw_cyclonedds / rmw_fastrtps do (ROS
/// topic /x = DDS topic rt/x, types named package::msg::dds_::Name_, idl/ros2.idl) and waits for
/// graspd's PoseArray and GraspArray of that image.

#include <cstdint>
#include <optional>
#include <string>

#include <tl/expected.hpp>

#include "participant.hpp"
#include "wire.hpp"

namespace graspd::fastdds {

/// How the camera pose reaches graspd: a latched static transform, a live broadcaster, or not at all.
enum class TfMode { kStatic, kDynamic, kNone };

struct Ros2Options {
  std::string depth_file;
  std::string camera_file;
  uint32_t domain = 0;
  double timeout_s = 10.0;  ///< for graspd to appear and answer, together
  std::string image_topic = "/camera/depth/image_rect_raw";
  std::string camera_info_topic = "/camera/depth/camera_info";
  std::string poses_topic = "/graspd/grasp_poses";
  std::string grasps_topic = "/graspd/grasps";
  std::string base_frame = "base_link";
  std::string camera_frame = "camera_depth_optical_frame";
  TfMode tf = TfMode::kStatic;
  std::optional<Stamp> stamp;  ///< empty = now
  TransportOptions transport;
};

/// "SEC" or "SEC.FRACTION" (decimal seconds, at most 9 fractional digits, read exactly).
tl::expected<Stamp, std::string> parse_stamp(const std::string& text);

/// The DDS topic of a ROS 2 topic name: /x -> rt/x (relative names resolve in the root namespace).
std::string dds_topic_of(const std::string& ros_name);

/// Publishes the transform, image and camera info, waits for graspd's answer, prints it on stdout;
/// returns the exit status (exit_codes.hpp).
int run_ros2(const Ros2Options& options);

}  // namespace graspd::fastdds
