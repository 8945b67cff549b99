#pragma once
/// @file
/// The ROS 2 front end's configuration: the `ros2:` section of graspd's YAML.

#include <string>
#include <vector>

namespace graspd {

class ConfigSection;
class ConfigSummary;

/// The ROS 2 front end (docs/ros2.md): depth images and camera_info from a ROS 2 camera driver on
/// rt/ topics, the camera pose from TF, results as geometry_msgs/PoseArray and graspd_msgs/GraspArray.
/// Topic names are ROS 2 names ("/camera/depth/image_rect_raw"); on the wire they are "rt/...".
struct Ros2Config {
  bool enabled = false;                                          ///< off: graspd opens no rt/ topic
  std::string image_topic = "/camera/depth/image_rect_raw";      ///< sensor_msgs/Image, 16UC1 or 32FC1
  std::string camera_info_topic = "/camera/depth/camera_info";   ///< sensor_msgs/CameraInfo
  std::string poses_topic = "/graspd/grasp_poses";               ///< geometry_msgs/PoseArray out
  std::string grasps_topic = "/graspd/grasps";                   ///< graspd_msgs/GraspArray out
  std::string joint_states_topic = "/joint_states";              ///< sensor_msgs/JointState in (arm planning)
  std::string arm_plans_topic = "/graspd/arm_plans";             ///< graspd_msgs/ArmPlanArray out (arm planning)
  std::string base_frame = "base_link";                          ///< TF frame the grasps are reported in
  std::string camera_frame;                 ///< TF frame of the optical frame; empty = the image's frame_id
  std::vector<double> T_base_camera;        ///< 16 values, row-major: a fixed camera pose, TF not used
  double pair_tolerance_s = 0.005;          ///< image and camera_info stamps at most this far apart
  double tf_tolerance_s = 0.1;              ///< a dynamic transform at most this far from the image stamp
  double tf_cache_s = 10.0;                 ///< how much history of rt/tf is kept
  double wait_s = 0.5;                      ///< an image waits this long for its camera_info and transform
  int max_in_flight = 1;                    ///< images in the pipeline at once; newer ones replace a waiting one
  double log_period_s = 5.0;                ///< the same input problem is logged at most this often

  /// Reads its section of the YAML over the defaults (load_config; unknown keys are errors).
  void read(ConfigSection& section);
  /// Its part of the start-up log line (Config::summary).
  void summarize(ConfigSummary& summary) const;
  std::vector<std::string> validate() const;
};

}  // namespace graspd
