#pragma once
/// @file
/// A ROS 2 depth camera as graspd's ROS 2 front end sees it on the wire (docs/ros2.md): a
/// sensor_msgs Image + CameraInfo on rt/ topics, the camera pose on rt/tf_static or rt/tf, and
/// graspd's answers (geometry_msgs PoseArray, graspd_msgs GraspArray). It is what a ROS 2 driver
/// over rmw_cyclonedds writes, with no ROS installed: for tests, benchmarks and demos.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "graspd/client/client.hpp"

namespace graspd::client {

/// The ROS 2 names a Ros2Camera uses (graspd's ros2.* defaults).
struct Ros2CameraTopics {
  std::string image = "/camera/depth/image_rect_raw";
  std::string camera_info = "/camera/depth/camera_info";
  std::string poses = "/graspd/grasp_poses";
  std::string grasps = "/graspd/grasps";
  std::string base_frame = "base_link";
  std::string camera_frame = "camera_depth_optical_frame";
};

/// A ROS 2 time stamp (builtin_interfaces/Time).
struct Ros2Stamp {
  int32_t sec = 0;
  uint32_t nanosec = 0;
};

class Ros2Camera {
 public:
  using Topics = Ros2CameraTopics;
  using Stamp = Ros2Stamp;
  /// One image and its camera_info. The overrides make the broken input a driver can send.
  struct Shot {
    cv::Mat depth;                 ///< CV_16UC1 millimetres or CV_32FC1 metres
    formats::CameraInfo camera;             ///< K (and its size) for the camera_info
    Stamp stamp;
    std::string encoding = "";     ///< empty: 16UC1 or 32FC1 from the depth type
    int info_width = -1;           ///< camera_info size; -1 = the image's
    int info_height = -1;
    bool with_info = true;         ///< false: the image alone
  };
  /// graspd's answer to one image.
  struct Answer {
    std::optional<uint8_t> status;        ///< GraspArray status (graspd_msgs constants); none = no answer
    std::string message;
    size_t grasps = 0;                    ///< in the GraspArray
    bool has_poses = false;               ///< a PoseArray arrived (only for served images)
    std::string poses_frame;
    std::vector<Eigen::Isometry3d> poses;  ///< TCP poses in poses_frame, best first
    bool ok() const;                       ///< status ok and the PoseArray arrived
  };

  /// Joins `domain` (config_xml: Cyclone XML; empty = graspd's built-in loopback config).
  explicit Ros2Camera(uint32_t domain, Topics topics = {}, const std::string& config_xml = "");
  ~Ros2Camera();
  Ros2Camera(const Ros2Camera&) = delete;
  Ros2Camera& operator=(const Ros2Camera&) = delete;

  /// Waits until graspd reads the camera topics and the camera reads graspd's answers.
  bool wait_connected(std::chrono::duration<double> timeout);
  /// Publishes the camera pose (base frame <- camera frame): latched on rt/tf_static, or on rt/tf
  /// with `stamp` as a live broadcaster would.
  void broadcast(const Eigen::Isometry3d& T_base_camera, bool is_static, Stamp stamp = {});
  /// Publishes the image (and its camera_info, before and after it), best effort as ROS 2 sensor data.
  void publish(const Shot& shot);
  /// Waits for the answer to the shot's stamp: the GraspArray, and the PoseArray when it is ok.
  /// Sensor data is best effort, so the shot is sent again when nothing came back for 2 s.
  Answer await(const Shot& shot, std::chrono::duration<double> timeout);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::client
