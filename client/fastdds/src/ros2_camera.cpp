#include "ros2_camera.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <optional>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "camera_files.hpp"
#include "exit_codes.hpp"
#include "ros2PubSubTypes.h"
#include "shutdown.hpp"

namespace graspd::fastdds {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;
namespace gm = geometry_msgs::msg::dds_;
namespace sm = sensor_msgs::msg::dds_;
namespace tf2 = tf2_msgs::msg::dds_;
namespace gd = graspd_msgs::msg::dds_;

/// A best-effort image may be lost: send it again when graspd said nothing for this long.
constexpr auto kResendAfter = std::chrono::seconds(2);
/// After a failed GraspArray, how long a PoseArray of the same image may still arrive.
constexpr auto kGraceAfterFailure = std::chrono::milliseconds(500);
/// How long graspd's transform reader may take to match and take the transform.
constexpr auto kTfMatchWait = std::chrono::seconds(1);
/// After the matches on our side, time for graspd to take in our writers' discovery data: a
/// best-effort sample from a writer it does not know yet is dropped (and then resent after kResendAfter).
constexpr auto kDiscoverySettle = std::chrono::milliseconds(100);

// ROS 2 sensor-data QoS (rclcpp::SensorDataQoS) for the camera's streams.
constexpr int32_t kSensorDepth = 5;
// tf2_ros::TransformBroadcaster / StaticTransformBroadcaster.
constexpr int32_t kTfDepth = 100;
constexpr int32_t kReplyDepth = 10;

const char* grasp_array_status_name(uint8_t s) {
  namespace c = gd::GraspArray_Constants;
  switch (s) {
    case c::STATUS_OK:
      return "ok";
    case c::STATUS_INVALID_INPUT:
      return "invalid_input";
    case c::STATUS_UNAVAILABLE:
      return "unavailable";
    case c::STATUS_WORKER_FAILED:
      return "worker_failed";
    case c::STATUS_TIMEOUT:
      return "timeout";
    case c::STATUS_INTERNAL_ERROR:
      return "internal_error";
    default:
      return "unknown";
  }
}

std_msgs::msg::dds_::Header_ header(const Stamp& stamp, const std::string& frame_id) {
  std_msgs::msg::dds_::Header_ h;
  h.stamp().sec(stamp.sec);
  h.stamp().nanosec(stamp.nanosec);
  h.frame_id(frame_id);
  return h;
}

bool same_stamp(const std_msgs::msg::dds_::Header_& h, const Stamp& stamp) {
  return h.stamp().sec() == stamp.sec && h.stamp().nanosec() == stamp.nanosec;
}

sm::Image_ make_image(DepthImage depth, const std_msgs::msg::dds_::Header_& h) {
  sm::Image_ img;
  img.header(h);
  img.height(depth.height);
  img.width(depth.width);
  img.encoding(depth.encoding);
  img.is_bigendian(0);
  img.step(depth.step);
  img.data(std::move(depth.data));
  return img;
}

sm::CameraInfo_ make_camera_info(const CameraFile& camera, const std_msgs::msg::dds_::Header_& h) {
  sm::CameraInfo_ info;
  info.header(h);
  info.height(camera.height);
  info.width(camera.width);
  info.distortion_model(camera.distortion_model);
  info.d(camera.d);
  info.k(camera.k);
  info.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  const auto& k = camera.k;
  info.p({k[0], k[1], k[2], 0, k[3], k[4], k[5], 0, k[6], k[7], k[8], 0});  // [K | 0]: a monocular camera
  info.binning_x(0);
  info.binning_y(0);
  return info;  // roi zero: the full image
}

tf2::TFMessage_ make_tf(const CameraFile& camera, const Ros2Options& o, const Stamp& stamp) {
  const RigidTransform pose = camera_pose(camera);
  gm::TransformStamped_ t;
  t.header(header(stamp, o.base_frame));
  t.child_frame_id(o.camera_frame);
  t.transform().translation().x(pose.translation[0]);
  t.transform().translation().y(pose.translation[1]);
  t.transform().translation().z(pose.translation[2]);
  t.transform().rotation().x(pose.rotation_xyzw[0]);
  t.transform().rotation().y(pose.rotation_xyzw[1]);
  t.transform().rotation().z(pose.rotation_xyzw[2]);
  t.transform().rotation().w(pose.rotation_xyzw[3]);
  tf2::TFMessage_ msg;
  msg.transforms().push_back(t);
  return msg;
}

json answer_json(const gm::PoseArray_* poses, const gd::GraspArray_* grasps, const Stamp& stamp) {
  json pose_list = json::array();
  if (poses) {
    for (const auto& p : poses->poses()) {
      pose_list.push_back({{"position", point_json(p.position())}, {"orientation", quaternion_wxyz_json(p.orientation())}});
    }
  }
  json grasp_list = json::array();
  if (grasps) {
    for (const auto& g : grasps->grasps()) {
      grasp_list.push_back({{"position", point_json(g.pose().position())},
                            {"orientation", quaternion_wxyz_json(g.pose().orientation())},
                            {"width", g.width()},
                            {"confidence", g.confidence()},
                            {"contact", point_json(g.contact())},
                            {"pixel", {g.pixel_u(), g.pixel_v()}},
                            {"collision_free", g.collision_free()}});
    }
  }
  return {{"status", grasps ? grasp_array_status_name(grasps->status()) : "timeout"},
          {"message", grasps ? grasps->message() : std::string()},
          {"frame_id", poses    ? poses->header().frame_id()
                       : grasps ? grasps->header().frame_id()
                                : std::string()},
          {"stamp", {stamp.sec, stamp.nanosec}},
          {"poses", pose_list},
          {"grasps", grasp_list}};
}

/// Takes every sample of a reader, keeping the first whose header carries `stamp`.
template <class Message>
void take_matching(dds::DataReader* reader, const Stamp& stamp, std::optional<Message>& kept) {
  Message m;
  dds::SampleInfo info;
  while (reader->take_next_sample(&m, &info) == ReturnCode::RETCODE_OK) {
    if (info.valid_data && !kept && same_stamp(m.header(), stamp)) kept = m;
  }
}

}  // namespace

tl::expected<Stamp, std::string> parse_stamp(const std::string& text) {
  const auto bad = [&] {
    return tl::unexpected("--stamp '" + text +
                          "' is not SEC or SEC.FRACTION (decimal seconds, at most 9 digits after the point)");
  };
  const size_t dot = text.find('.');
  const std::string sec = text.substr(0, dot);
  const std::string frac = dot == std::string::npos ? "" : text.substr(dot + 1);
  const auto digits = [](const std::string& s) { return s.find_first_not_of("0123456789") == std::string::npos; };
  if (sec.empty() || sec.size() > 10 || !digits(sec) || frac.size() > 9 || !digits(frac)) return bad();
  if (dot != std::string::npos && frac.empty()) return bad();
  const long long s = std::stoll(sec);
  if (s > INT32_MAX) return bad();
  Stamp out;
  out.sec = static_cast<int32_t>(s);
  out.nanosec = frac.empty() ? 0u : static_cast<uint32_t>(std::stoul(frac + std::string(9 - frac.size(), '0')));
  return out;
}

std::string dds_topic_of(const std::string& ros_name) {
  return "rt/" + (!ros_name.empty() && ros_name[0] == '/' ? ros_name.substr(1) : ros_name);
}

int run_ros2(const Ros2Options& o) {
  auto files = read_request_files(o.camera_file, o.depth_file);
  if (!files) {
    spdlog::error("{}", files.error());
    return kExitBadInput;
  }
  const CameraFile& camera = files->camera;
  const Stamp stamp = o.stamp.value_or(now_stamp());
  const auto h = header(stamp, o.camera_frame);
  const std::string encoding = files->depth.encoding;
  sm::Image_ image = make_image(std::move(files->depth), h);
  sm::CameraInfo_ info = make_camera_info(camera, h);
  tf2::TFMessage_ tf = make_tf(camera, o, stamp);

  const auto deadline = deadline_after(o.timeout_s);

  Participant participant(o.domain, o.transport);
  const auto sensor = writer_qos(dds::BEST_EFFORT_RELIABILITY_QOS, dds::VOLATILE_DURABILITY_QOS,
                                 dds::KEEP_LAST_HISTORY_QOS, kSensorDepth);
  auto* images = participant.writer(participant.topic<sm::Image_PubSubType>(dds_topic_of(o.image_topic)), sensor);
  auto* infos =
      participant.writer(participant.topic<sm::CameraInfo_PubSubType>(dds_topic_of(o.camera_info_topic)), sensor);
  const auto reply =
      reader_qos(dds::RELIABLE_RELIABILITY_QOS, dds::VOLATILE_DURABILITY_QOS, dds::KEEP_LAST_HISTORY_QOS, kReplyDepth);
  auto* poses = participant.reader(participant.topic<gm::PoseArray_PubSubType>(dds_topic_of(o.poses_topic)), reply);
  auto* grasps = participant.reader(participant.topic<gd::GraspArray_PubSubType>(dds_topic_of(o.grasps_topic)), reply);
  dds::DataWriter* transforms = nullptr;
  if (o.tf == TfMode::kStatic) {
    // Latched, as tf2_ros::StaticTransformBroadcaster: graspd gets it whenever it subscribes.
    transforms = participant.writer(
        participant.topic<tf2::TFMessage_PubSubType>("rt/tf_static"),
        writer_qos(dds::RELIABLE_RELIABILITY_QOS, dds::TRANSIENT_LOCAL_DURABILITY_QOS, dds::KEEP_LAST_HISTORY_QOS, 1));
    transforms->write(&tf);
  } else if (o.tf == TfMode::kDynamic) {
    transforms = participant.writer(
        participant.topic<tf2::TFMessage_PubSubType>("rt/tf"),
        writer_qos(dds::RELIABLE_RELIABILITY_QOS, dds::VOLATILE_DURABILITY_QOS, dds::KEEP_LAST_HISTORY_QOS, kTfDepth));
  }

  const auto matched = [&] {
    return matched_readers(images) > 0 && matched_readers(infos) > 0 && matched_writers(poses) > 0 &&
           matched_writers(grasps) > 0;
  };
  switch (wait_until(deadline, matched)) {
    case WaitOutcome::kDone:
      break;
    case WaitOutcome::kInterrupted:
      return report_interrupted();
    case WaitOutcome::kTimedOut:
      spdlog::error(
          "no graspd ROS 2 front end on DDS domain {} within {} s: readers of {} {}, of {} {}; writers of "
          "{} {}, of {} {} (is graspd running with ROS 2 topics enabled on this domain?)",
          o.domain, o.timeout_s, dds_topic_of(o.image_topic), matched_readers(images),
          dds_topic_of(o.camera_info_topic), matched_readers(infos), dds_topic_of(o.poses_topic),
          matched_writers(poses), dds_topic_of(o.grasps_topic), matched_writers(grasps));
      return kExitTimeout;
  }
  const auto settled = std::min(deadline, Clock::now() + kDiscoverySettle);
  if (transforms) {
    // The transform must be in graspd's buffer before the image arrives, or graspd cannot place it.
    const auto tf_deadline = std::min(deadline, Clock::now() + kTfMatchWait);
    if (wait_until(tf_deadline, [&] { return matched_readers(transforms) > 0; }) == WaitOutcome::kInterrupted) {
      return report_interrupted();
    }
    if (matched_readers(transforms) == 0) {
      spdlog::warn("no reader of {} matched: graspd may not know where the camera is",
                   transforms->get_topic()->get_name());
    } else if (o.tf == TfMode::kStatic) {
      transforms->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
    }
  }
  if (wait_until(settled, [] { return false; }) == WaitOutcome::kInterrupted) return report_interrupted();

  const auto publish = [&] {
    if (o.tf == TfMode::kDynamic) transforms->write(&tf);  // a live broadcaster sends it around every image
    // A camera streaming at 30 Hz makes up for a lost best-effort camera_info with the next frame;
    // this client sends one image, so it sends the camera_info on both sides of it (graspd pairs
    // by stamp, and a second camera_info of the same stamp changes nothing).
    infos->write(&info);
    images->write(&image);
    infos->write(&info);
    if (o.tf == TfMode::kDynamic) transforms->write(&tf);
  };
  spdlog::info("publishing {}x{} {} image stamped {}.{:09d} in {} on domain {}", image.width(), image.height(),
               encoding, stamp.sec, stamp.nanosec, o.camera_frame, o.domain);
  publish();
  auto last_sent = Clock::now();

  std::optional<gm::PoseArray_> pose_array;
  std::optional<gd::GraspArray_> grasp_array;
  std::optional<Clock::time_point> grace_end;
  const auto answered = [&] {
    take_matching(poses, stamp, pose_array);
    take_matching(grasps, stamp, grasp_array);
    if (pose_array && grasp_array) return true;
    const auto now = Clock::now();
    if (grasp_array && grasp_array->status() != gd::GraspArray_Constants::STATUS_OK) {
      if (!grace_end) grace_end = now + kGraceAfterFailure;
      return now >= *grace_end;
    }
    if (!pose_array && !grasp_array && now - last_sent >= kResendAfter) {
      spdlog::info("no answer yet: sending the image and camera info again (best effort may lose them)");
      publish();
      last_sent = now;
    }
    return false;
  };
  const WaitOutcome outcome = wait_until(deadline, answered);
  if (outcome == WaitOutcome::kInterrupted) return report_interrupted();
  const bool failed = grasp_array && grasp_array->status() != gd::GraspArray_Constants::STATUS_OK;
  if (outcome == WaitOutcome::kTimedOut && !failed) {
    spdlog::error("no answer to the image stamped {}.{:09d} within {} s (PoseArray on {}: {}, GraspArray on {}: {})",
                  stamp.sec, stamp.nanosec, o.timeout_s, dds_topic_of(o.poses_topic), pose_array ? "yes" : "no",
                  dds_topic_of(o.grasps_topic), grasp_array ? "yes" : "no");
    return kExitTimeout;
  }
  std::cout << answer_json(pose_array ? &*pose_array : nullptr, &*grasp_array, stamp).dump() << std::endl;
  if (failed) {
    spdlog::error("graspd answered {}: {}", grasp_array_status_name(grasp_array->status()), grasp_array->message());
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace graspd::fastdds
