#pragma once
/// @file
/// Between ROS 2 messages and graspd's own: a depth image with its camera_info becomes a
/// DepthFrame, a GraspResult becomes a geometry_msgs/PoseArray and a graspd_msgs/GraspArray, its
/// arm plans a graspd_msgs/ArmPlanArray.
/// Each "Message" struct owns the memory its generated sample points at (sample() lends it).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <tl/expected.hpp>

#include "graspd/common/wire.hpp"
#include "graspd/ros2/names.hpp"

namespace graspd::ros2 {

/// Why an image could not be served; each has a counter in the Ros2Status.
enum class InputProblem { NoCameraInfo, NoTransform, UnsupportedEncoding, SizeMismatch, InvalidCameraInfo };

/// The snake_case name of a problem ("no_camera_info", ...), as the status and the logs name it.
const char* problem_name(InputProblem problem);

struct InputError {
  InputProblem problem;
  std::string message;
};

/// A ROS 2 stamp.
struct Stamp {
  int32_t sec = 0;
  uint32_t nanosec = 0;
  double seconds() const { return ros2::seconds(sec, nanosec); }
  bool operator==(const Stamp& o) const { return sec == o.sec && nanosec == o.nanosec; }
};

/// A sensor_msgs/Image copied out of its DDS sample.
struct ImageMessage {
  Stamp stamp;
  std::string frame_id;
  uint32_t height = 0, width = 0;
  std::string encoding;
  uint8_t is_bigendian = 0;
  uint32_t step = 0;
  std::vector<uint8_t> data;

  static ImageMessage copy_of(const sensor_msgs_msg_dds__Image_& image);
};

/// The part of a sensor_msgs/CameraInfo graspd uses, copied out of its DDS sample.
struct CameraInfoMessage {
  Stamp stamp;
  std::string frame_id;
  uint32_t height = 0, width = 0;
  std::string distortion_model;
  std::vector<double> d;
  double k[9] = {0};
  uint32_t binning_x = 0, binning_y = 0;
  uint32_t roi_x = 0, roi_y = 0, roi_height = 0, roi_width = 0;

  static CameraInfoMessage copy_of(const sensor_msgs_msg_dds__CameraInfo_& info);
};

/// The depth encodings graspd takes: 16UC1 millimetres, 32FC1 metres.
tl::expected<void, InputError> check_encoding(const ImageMessage& image);

/// A graspd DepthFrame with its own memory.
struct DepthFrameMessage {
  std::string frame_id, stream_id, encoding, distortion_model;
  std::vector<double> d;
  std::vector<uint8_t> data;
  graspd_v1_DepthFrame fields{};  ///< scalars and arrays; pointers are set by sample()

  /// The sample to write: valid while this object lives and is not changed.
  graspd_v1_DepthFrame sample() const;
};

/// Builds the DepthFrame of an image, its camera_info and the camera pose. Checks what ROS
/// leaves to convention: the encoding, row step and data size, the camera_info's size, and that
/// the intrinsics are plain (no binning, no ROI: graspd would have to rescale K). Big-endian
/// images are byte-swapped. `stream_id` names the stream for perception's averaging.
tl::expected<DepthFrameMessage, InputError> to_depth_frame(ImageMessage image, const CameraInfoMessage& info,
                                                           const Eigen::Isometry3d& T_base_camera,
                                                           uint64_t request_id, const std::string& stream_id);

/// A geometry_msgs/PoseArray with its own memory.
struct PoseArrayMessage {
  std::string frame_id;
  Stamp stamp;
  std::vector<geometry_msgs_msg_dds__Pose_> poses;
  geometry_msgs_msg_dds__PoseArray_ sample() const;
};

/// A graspd_msgs/GraspArray with its own memory.
struct GraspArrayMessage {
  std::string frame_id, message;
  Stamp stamp;
  uint8_t status = 0;
  std::vector<graspd_msgs_msg_dds__Grasp_> grasps;
  graspd_msgs_msg_dds__GraspArray_ sample() const;
};

/// A graspd_msgs/ArmPlanArray with its own memory: each plan's three trajectories as
/// trajectory_msgs/JointTrajectory (positions and velocities; time_from_start).
struct ArmPlanArrayMessage {
  struct Trajectory {
    std::vector<std::string> joint_names;
    std::vector<double> times_s;                    ///< per point, s from the trajectory's start
    std::vector<std::vector<double>> positions, velocities;  ///< per point
  };
  struct Plan {
    uint32_t grasp_index = 0;
    uint8_t status = 0;  ///< graspd_msgs ArmPlan STATUS_*
    std::string reason;
    Trajectory to_pregrasp, approach, lift;
    double planning_ms = 0;
  };
  std::string frame_id, robot;
  Stamp stamp;
  std::vector<std::string> joint_names;
  std::vector<double> start;
  std::vector<Plan> plans;
  /// The sample lends this message's memory and buffers it fills here: valid until the next call
  /// of sample() and while the message lives.
  graspd_msgs_msg_dds__ArmPlanArray_ sample() const;

 private:
  mutable std::vector<std::vector<char*>> names_;
  mutable std::vector<std::vector<trajectory_msgs_msg_dds__JointTrajectoryPoint_>> points_;
  mutable std::vector<graspd_msgs_msg_dds__ArmPlan_> plans_;
};

/// The GraspArray status of a result status.
uint8_t grasp_array_status(graspd_v2_ResultStatus status);

/// The grasps of a result as a PoseArray (TCP poses in the base frame, best first).
PoseArrayMessage to_pose_array(const graspd_v3_GraspResult& result, const std::string& base_frame);
/// The whole result as a GraspArray (status, message and every grasp).
GraspArrayMessage to_grasp_array(const graspd_v3_GraspResult& result, const std::string& base_frame);
/// A result's arm plans as an ArmPlanArray; the header as the GraspArray's of the same image.
ArmPlanArrayMessage to_arm_plan_array(const graspd_v1_ArmPlanResult& plans, const std::string& base_frame);
/// The answer to an image graspd could not use.
GraspArrayMessage rejection(const Stamp& stamp, const std::string& base_frame, const InputError& error);

}  // namespace graspd::ros2
