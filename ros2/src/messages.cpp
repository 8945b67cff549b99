#include "graspd/ros2/messages.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "graspd/common/geometry.hpp"

namespace graspd::ros2 {
namespace {

constexpr const char* kMillimetres = "16UC1";
constexpr const char* kMetres = "32FC1";

tl::unexpected<InputError> fail(InputProblem problem, std::string message) {
  return tl::unexpected(InputError{problem, std::move(message)});
}

std::string stamp_text(const Stamp& s) { return fmt::format("{}.{:09d}", s.sec, s.nanosec); }

}  // namespace

const char* problem_name(InputProblem problem) {
  switch (problem) {
    case InputProblem::NoCameraInfo: return "no_camera_info";
    case InputProblem::NoTransform: return "no_transform";
    case InputProblem::UnsupportedEncoding: return "unsupported_encoding";
    case InputProblem::SizeMismatch: return "size_mismatch";
    case InputProblem::InvalidCameraInfo: return "invalid_camera_info";
  }
  return "unknown";
}

ImageMessage ImageMessage::copy_of(const sensor_msgs_msg_dds__Image_& image) {
  ImageMessage m;
  m.stamp = {image.header.stamp.sec, image.header.stamp.nanosec};
  m.frame_id = wire::to_string(image.header.frame_id);
  m.height = image.height;
  m.width = image.width;
  m.encoding = wire::to_string(image.encoding);
  m.is_bigendian = image.is_bigendian;
  m.step = image.step;
  m.data = wire::to_vector<uint8_t>(image.data);
  return m;
}

CameraInfoMessage CameraInfoMessage::copy_of(const sensor_msgs_msg_dds__CameraInfo_& info) {
  CameraInfoMessage m;
  m.stamp = {info.header.stamp.sec, info.header.stamp.nanosec};
  m.frame_id = wire::to_string(info.header.frame_id);
  m.height = info.height;
  m.width = info.width;
  m.distortion_model = wire::to_string(info.distortion_model);
  m.d = wire::to_vector<double>(info.d);
  std::copy(info.k, info.k + 9, m.k);
  m.binning_x = info.binning_x;
  m.binning_y = info.binning_y;
  m.roi_x = info.roi.x_offset;
  m.roi_y = info.roi.y_offset;
  m.roi_height = info.roi.height;
  m.roi_width = info.roi.width;
  return m;
}

tl::expected<void, InputError> check_encoding(const ImageMessage& image) {
  if (image.encoding == kMillimetres || image.encoding == kMetres) return {};
  return fail(InputProblem::UnsupportedEncoding,
              fmt::format("image encoding '{}' is not a depth encoding graspd takes (16UC1 millimetres or "
                          "32FC1 metres)",
                          image.encoding));
}

graspd_v1_DepthFrame DepthFrameMessage::sample() const {
  graspd_v1_DepthFrame f = fields;
  f.header.frame_id = wire::lend(frame_id);
  f.stream_id = wire::lend(stream_id);
  f.encoding = wire::lend(encoding);
  f.camera.distortion_model = wire::lend(distortion_model);
  wire::lend(f.camera.d, d);
  wire::lend(f.data, data);
  f.target = {};
  f.target.kind = graspd_v1_TARGET_NONE;
  return f;
}

tl::expected<DepthFrameMessage, InputError> to_depth_frame(ImageMessage image, const CameraInfoMessage& info,
                                                           const Eigen::Isometry3d& T_base_camera,
                                                           uint64_t request_id, const std::string& stream_id) {
  if (auto ok = check_encoding(image); !ok) return tl::unexpected(ok.error());
  const uint32_t bytes_per_pixel = image.encoding == kMillimetres ? 2 : 4;
  if (image.width == 0 || image.height == 0) {
    return fail(InputProblem::SizeMismatch, fmt::format("image is {}x{}", image.width, image.height));
  }
  if (static_cast<uint64_t>(image.step) < static_cast<uint64_t>(image.width) * bytes_per_pixel ||
      image.step % bytes_per_pixel != 0) {
    return fail(InputProblem::SizeMismatch, fmt::format("image step {} does not fit {} pixels of {} bytes",
                                                        image.step, image.width, bytes_per_pixel));
  }
  if (image.data.size() != static_cast<size_t>(image.step) * image.height) {
    return fail(InputProblem::SizeMismatch, fmt::format("image data has {} bytes, step x height is {}",
                                                        image.data.size(),
                                                        static_cast<size_t>(image.step) * image.height));
  }
  if (info.width != image.width || info.height != image.height) {
    return fail(InputProblem::SizeMismatch, fmt::format("camera_info is {}x{} but the image is {}x{}", info.width,
                                                        info.height, image.width, image.height));
  }
  const bool full_roi = (info.roi_width == 0 && info.roi_height == 0 && info.roi_x == 0 && info.roi_y == 0) ||
                        (info.roi_x == 0 && info.roi_y == 0 && info.roi_width == info.width &&
                         info.roi_height == info.height);
  if (info.binning_x > 1 || info.binning_y > 1 || !full_roi) {
    return fail(InputProblem::InvalidCameraInfo,
                fmt::format("camera_info has binning {}x{} or a region of interest; graspd takes full-resolution "
                            "images (binning 0 or 1, no ROI)",
                            info.binning_x, info.binning_y));
  }
  if (!(info.k[0] > 0 && info.k[4] > 0) || !std::isfinite(info.k[2]) || !std::isfinite(info.k[5])) {
    return fail(InputProblem::InvalidCameraInfo,
                fmt::format("camera_info K has fx = {}, fy = {}: not a calibrated camera", info.k[0], info.k[4]));
  }
  if (image.is_bigendian) {
    for (size_t i = 0; i + bytes_per_pixel <= image.data.size(); i += bytes_per_pixel) {
      std::reverse(image.data.begin() + i, image.data.begin() + i + bytes_per_pixel);
    }
  }
  DepthFrameMessage m;
  m.frame_id = image.frame_id;
  m.stream_id = stream_id;
  m.encoding = image.encoding;
  // Every coefficient zero = no distortion (how ROS drivers describe rectified images).
  const bool distorted = std::any_of(info.d.begin(), info.d.end(), [](double c) { return c != 0; });
  m.distortion_model = distorted ? info.distortion_model : "";
  if (distorted) m.d = info.d;
  m.data = std::move(image.data);
  auto& f = m.fields;
  f.header.stamp = {image.stamp.sec, image.stamp.nanosec};
  f.request_id = request_id;
  f.camera.width = info.width;
  f.camera.height = info.height;
  std::copy(info.k, info.k + 9, f.camera.k);
  isometry_to_row_major(T_base_camera, f.T_base_camera);
  f.height = image.height;
  f.width = image.width;
  f.is_bigendian = 0;
  f.step = image.step;
  return m;
}

geometry_msgs_msg_dds__PoseArray_ PoseArrayMessage::sample() const {
  geometry_msgs_msg_dds__PoseArray_ p{};
  p.header.stamp = {stamp.sec, stamp.nanosec};
  p.header.frame_id = wire::lend(frame_id);
  wire::lend(p.poses, poses);
  return p;
}

graspd_msgs_msg_dds__GraspArray_ GraspArrayMessage::sample() const {
  graspd_msgs_msg_dds__GraspArray_ g{};
  g.header.stamp = {stamp.sec, stamp.nanosec};
  g.header.frame_id = wire::lend(frame_id);
  g.status = status;
  g.message = wire::lend(message);
  wire::lend(g.grasps, grasps);
  return g;
}

uint8_t grasp_array_status(graspd_v2_ResultStatus status) {
  switch (status) {
    case graspd_v2_STATUS_OK: return graspd_msgs_msg_dds__GraspArray_Constants_STATUS_OK;
    case graspd_v2_STATUS_INVALID_FRAME: return graspd_msgs_msg_dds__GraspArray_Constants_STATUS_INVALID_INPUT;
    case graspd_v2_STATUS_UNAVAILABLE: return graspd_msgs_msg_dds__GraspArray_Constants_STATUS_UNAVAILABLE;
    case graspd_v2_STATUS_WORKER_FAILED: return graspd_msgs_msg_dds__GraspArray_Constants_STATUS_WORKER_FAILED;
    case graspd_v2_STATUS_TIMEOUT: return graspd_msgs_msg_dds__GraspArray_Constants_STATUS_TIMEOUT;
    case graspd_v2_STATUS_INTERNAL_ERROR: return graspd_msgs_msg_dds__GraspArray_Constants_STATUS_INTERNAL_ERROR;
    // GraspArray's constants are published: a skipped image is "unavailable" there, and the
    // message, which starts "skipped:", says why.
    case graspd_v2_STATUS_SKIPPED: return graspd_msgs_msg_dds__GraspArray_Constants_STATUS_UNAVAILABLE;
  }
  return graspd_msgs_msg_dds__GraspArray_Constants_STATUS_INTERNAL_ERROR;
}

namespace {
geometry_msgs_msg_dds__Pose_ ros_pose(const graspd_v1_Pose& p) {
  return {{p.position.x, p.position.y, p.position.z},
          {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w}};
}
}  // namespace

PoseArrayMessage to_pose_array(const graspd_v3_GraspResult& result, const std::string& base_frame) {
  PoseArrayMessage m;
  m.frame_id = base_frame;
  m.stamp = {result.header.stamp.sec, result.header.stamp.nanosec};
  for (uint32_t i = 0; i < result.grasps._length; ++i) m.poses.push_back(ros_pose(result.grasps._buffer[i].pose_base));
  return m;
}

GraspArrayMessage to_grasp_array(const graspd_v3_GraspResult& result, const std::string& base_frame) {
  GraspArrayMessage m;
  m.frame_id = base_frame;
  m.stamp = {result.header.stamp.sec, result.header.stamp.nanosec};
  m.status = grasp_array_status(result.status);
  m.message = wire::to_string(result.message);
  for (uint32_t i = 0; i < result.grasps._length; ++i) {
    const auto& g = result.grasps._buffer[i];
    graspd_msgs_msg_dds__Grasp_ out{};
    out.pose = ros_pose(g.pose_base);
    out.width = g.width;
    out.confidence = g.confidence;
    out.contact = {g.contact_base.x, g.contact_base.y, g.contact_base.z};
    out.pixel_u = g.pixel_u;
    out.pixel_v = g.pixel_v;
    out.collision_free = g.collision_free;
    m.grasps.push_back(out);
  }
  return m;
}

namespace {

uint8_t arm_plan_status(graspd_v1_ArmPlanStatus s) {
  switch (s) {
    case graspd_v1_ARM_PLANNED: return graspd_msgs_msg_dds__ArmPlan_Constants_STATUS_PLANNED;
    case graspd_v1_ARM_START_INVALID: return graspd_msgs_msg_dds__ArmPlan_Constants_STATUS_START_INVALID;
    case graspd_v1_ARM_OUT_OF_REACH: return graspd_msgs_msg_dds__ArmPlan_Constants_STATUS_OUT_OF_REACH;
    case graspd_v1_ARM_NO_IK: return graspd_msgs_msg_dds__ArmPlan_Constants_STATUS_NO_IK;
    case graspd_v1_ARM_GRASP_COLLIDES: return graspd_msgs_msg_dds__ArmPlan_Constants_STATUS_GRASP_COLLIDES;
    case graspd_v1_ARM_APPROACH_BLOCKED: return graspd_msgs_msg_dds__ArmPlan_Constants_STATUS_APPROACH_BLOCKED;
    case graspd_v1_ARM_LIFT_BLOCKED: return graspd_msgs_msg_dds__ArmPlan_Constants_STATUS_LIFT_BLOCKED;
    case graspd_v1_ARM_NO_PATH: return graspd_msgs_msg_dds__ArmPlan_Constants_STATUS_NO_PATH;
  }
  return graspd_msgs_msg_dds__ArmPlan_Constants_STATUS_NO_PATH;
}

std::vector<std::string> strings(const dds_sequence_string& seq) {
  std::vector<std::string> out;
  for (uint32_t i = 0; i < seq._length; ++i) out.emplace_back(seq._buffer[i] ? seq._buffer[i] : "");
  return out;
}

ArmPlanArrayMessage::Trajectory trajectory(const graspd_v1_JointTrajectory& t) {
  ArmPlanArrayMessage::Trajectory out;
  out.joint_names = strings(t.joint_names);
  for (uint32_t i = 0; i < t.points._length; ++i) {
    const auto& p = t.points._buffer[i];
    out.times_s.push_back(p.time_from_start);
    out.positions.push_back(wire::to_vector<double>(p.positions));
    out.velocities.push_back(wire::to_vector<double>(p.velocities));
  }
  return out;
}

}  // namespace

graspd_msgs_msg_dds__ArmPlanArray_ ArmPlanArrayMessage::sample() const {
  names_.clear();
  points_.clear();
  plans_.clear();
  const auto lend_names = [&](const std::vector<std::string>& names) {
    auto& ptrs = names_.emplace_back();
    for (const auto& n : names) ptrs.push_back(wire::lend(n));
    dds_sequence_string seq{};
    wire::lend(seq, ptrs);
    return seq;
  };
  // Every buffer is filled before any is lent: vectors of vectors keep their elements' memory
  // when they grow, but not the element vectors' own addresses.
  names_.reserve(1 + 3 * plans.size());
  points_.reserve(3 * plans.size());
  const auto lend_trajectory = [&](const Trajectory& t) {
    trajectory_msgs_msg_dds__JointTrajectory_ out{};
    out.header.stamp = {stamp.sec, stamp.nanosec};
    out.header.frame_id = wire::lend(frame_id);
    out.joint_names = lend_names(t.joint_names);
    auto& points = points_.emplace_back();
    for (size_t i = 0; i < t.times_s.size(); ++i) {
      trajectory_msgs_msg_dds__JointTrajectoryPoint_ p{};
      wire::lend(p.positions, t.positions[i]);
      wire::lend(p.velocities, t.velocities[i]);
      const double whole = std::floor(t.times_s[i]);
      const auto nanosec = static_cast<uint32_t>(std::lround((t.times_s[i] - whole) * 1e9));
      using Duration = builtin_interfaces_msg_dds__Duration_;
      p.time_from_start = nanosec >= 1000000000u ? Duration{static_cast<int32_t>(whole) + 1, 0}
                                                 : Duration{static_cast<int32_t>(whole), nanosec};
      points.push_back(p);
    }
    wire::lend(out.points, points);
    return out;
  };
  for (const Plan& plan : plans) {
    graspd_msgs_msg_dds__ArmPlan_ p{};
    p.grasp_index = plan.grasp_index;
    p.status = plan.status;
    p.reason = wire::lend(plan.reason);
    p.to_pregrasp = lend_trajectory(plan.to_pregrasp);
    p.approach = lend_trajectory(plan.approach);
    p.lift = lend_trajectory(plan.lift);
    p.planning_ms = plan.planning_ms;
    plans_.push_back(p);
  }
  graspd_msgs_msg_dds__ArmPlanArray_ a{};
  a.header.stamp = {stamp.sec, stamp.nanosec};
  a.header.frame_id = wire::lend(frame_id);
  a.robot = wire::lend(robot);
  a.joint_names = lend_names(joint_names);
  wire::lend(a.start, start);
  wire::lend(a.plans, plans_);
  return a;
}

ArmPlanArrayMessage to_arm_plan_array(const graspd_v1_ArmPlanResult& r, const std::string& base_frame) {
  ArmPlanArrayMessage m;
  m.frame_id = base_frame;
  m.stamp = {r.header.stamp.sec, r.header.stamp.nanosec};
  m.robot = wire::to_string(r.robot);
  m.joint_names = strings(r.joint_names);
  m.start = wire::to_vector<double>(r.start);
  for (uint32_t i = 0; i < r.plans._length; ++i) {
    const auto& p = r.plans._buffer[i];
    m.plans.push_back({p.grasp_index, arm_plan_status(p.status), wire::to_string(p.reason), trajectory(p.to_pregrasp),
                       trajectory(p.approach), trajectory(p.lift), p.planning_ms});
  }
  return m;
}

GraspArrayMessage rejection(const Stamp& stamp, const std::string& base_frame, const InputError& error) {
  GraspArrayMessage m;
  m.frame_id = base_frame;
  m.stamp = stamp;
  m.status = graspd_msgs_msg_dds__GraspArray_Constants_STATUS_INVALID_INPUT;
  m.message = fmt::format("image {}: {}", stamp_text(stamp), error.message);
  return m;
}

}  // namespace graspd::ros2
