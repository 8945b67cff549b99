#include "graspd/client/ros2_camera.hpp"

#include <thread>

#include "graspd/common/dds.hpp"
#include "graspd/common/endpoints.hpp"
#include "graspd/common/topics.hpp"
#include "graspd/config/config.hpp"
#include "graspd/ros2/names.hpp"

namespace graspd::client {

using Clock = std::chrono::steady_clock;

bool Ros2Camera::Answer::ok() const {
  return status && *status == graspd_msgs_msg_dds__GraspArray_Constants_STATUS_OK && has_poses;
}

struct Ros2Camera::Impl {
  Topics names;
  dds::Participant participant;
  dds::Writer<sensor_msgs_msg_dds__Image_> images;
  dds::Writer<sensor_msgs_msg_dds__CameraInfo_> infos;
  dds::Writer<tf2_msgs_msg_dds__TFMessage_> tf, tf_static;
  dds::Reader<geometry_msgs_msg_dds__PoseArray_> poses;
  dds::Reader<graspd_msgs_msg_dds__GraspArray_> grasps;
  dds::WaitSet waitset;

  Impl(uint32_t domain, Topics t, const std::string& xml)
      : names(std::move(t)),
        participant(domain, xml.empty() ? Config{}.dds_xml() : xml),
        images(participant, endpoints::ros2(ros2::dds_topic(names.image), dds::Qos::SensorData)),
        infos(participant, endpoints::ros2(ros2::dds_topic(names.camera_info), dds::Qos::SensorData)),
        tf(participant, endpoints::ros2(topics::kRosTf, dds::Qos::RosDefault)),
        tf_static(participant, endpoints::ros2(topics::kRosTfStatic, dds::Qos::Latest)),
        poses(participant, endpoints::ros2(ros2::dds_topic(names.poses), dds::Qos::RosDefault)),
        grasps(participant, endpoints::ros2(ros2::dds_topic(names.grasps), dds::Qos::RosDefault)),
        waitset(participant) {
    waitset.attach(poses);
    waitset.attach(grasps);
  }
};

Ros2Camera::Ros2Camera(uint32_t domain, Topics topics, const std::string& config_xml)
    : impl_(std::make_unique<Impl>(domain, std::move(topics), config_xml)) {}
Ros2Camera::~Ros2Camera() = default;

bool Ros2Camera::wait_connected(std::chrono::duration<double> timeout) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  auto& m = *impl_;
  while (Clock::now() < deadline) {
    if (m.images.matched() && m.infos.matched() && m.poses.matched() && m.grasps.matched()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

void Ros2Camera::broadcast(const Eigen::Isometry3d& T_base_camera, bool is_static, Stamp stamp) {
  geometry_msgs_msg_dds__TransformStamped_ ts{};
  ts.header.stamp = {stamp.sec, stamp.nanosec};
  ts.header.frame_id = wire::lend(impl_->names.base_frame);
  ts.child_frame_id = wire::lend(impl_->names.camera_frame);
  const Eigen::Quaterniond q(T_base_camera.rotation());
  const Eigen::Vector3d p = T_base_camera.translation();
  ts.transform.translation = {p.x(), p.y(), p.z()};
  ts.transform.rotation = {q.x(), q.y(), q.z(), q.w()};
  tf2_msgs_msg_dds__TFMessage_ m{};
  wire::lend(m.transforms, &ts, 1);
  (is_static ? impl_->tf_static : impl_->tf).write(m);
}

void Ros2Camera::publish(const Shot& s) {
  const std::string encoding = !s.encoding.empty() ? s.encoding : (s.depth.type() == CV_16UC1 ? "16UC1" : "32FC1");
  sensor_msgs_msg_dds__Image_ image{};
  image.header = {{s.stamp.sec, s.stamp.nanosec}, wire::lend(impl_->names.camera_frame)};
  image.height = static_cast<uint32_t>(s.depth.rows);
  image.width = static_cast<uint32_t>(s.depth.cols);
  image.encoding = wire::lend(encoding);
  image.step = static_cast<uint32_t>(s.depth.step[0]);
  wire::lend(image.data, s.depth.data, s.depth.total() * s.depth.elemSize());
  sensor_msgs_msg_dds__CameraInfo_ info{};
  const std::string model = s.camera.d.empty() ? "plumb_bob" : s.camera.distortion_model;
  const std::vector<double> d = s.camera.d.empty() ? std::vector<double>(5, 0.0) : s.camera.d;
  info.header = image.header;
  info.width = s.info_width >= 0 ? static_cast<uint32_t>(s.info_width) : image.width;
  info.height = s.info_height >= 0 ? static_cast<uint32_t>(s.info_height) : image.height;
  info.distortion_model = wire::lend(model);
  wire::lend(info.d, d);
  std::copy(s.camera.k.begin(), s.camera.k.end(), info.k);
  info.r[0] = info.r[4] = info.r[8] = 1;
  // P = [K | 0] for a monocular camera.
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) info.p[4 * r + c] = s.camera.k[3 * r + c];
  // One shot is not a 30 Hz stream whose next frame makes up for a lost best-effort camera_info:
  // it goes out on both sides of the image (graspd pairs by stamp; the second changes nothing).
  if (s.with_info) impl_->infos.write(info);
  impl_->images.write(image);
  if (s.with_info) impl_->infos.write(info);
}

Ros2Camera::Answer Ros2Camera::await(const Shot& shot, std::chrono::duration<double> timeout) {
  Answer a;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  auto resend = Clock::now() + std::chrono::seconds(2);
  const auto same = [&](const std_msgs_msg_dds__Header_& h) {
    return h.stamp.sec == shot.stamp.sec && h.stamp.nanosec == shot.stamp.nanosec;
  };
  auto& m = *impl_;
  while (Clock::now() < deadline) {
    m.waitset.wait(std::chrono::milliseconds(50));
    m.grasps.take_each([&](const graspd_msgs_msg_dds__GraspArray_& g) {
      if (!same(g.header) || a.status) return;
      a.status = g.status;
      a.message = wire::to_string(g.message);
      a.grasps = g.grasps._length;
    });
    m.poses.take_each([&](const geometry_msgs_msg_dds__PoseArray_& p) {
      if (!same(p.header) || a.has_poses) return;
      a.has_poses = true;
      a.poses_frame = wire::to_string(p.header.frame_id);
      for (uint32_t i = 0; i < p.poses._length; ++i) {
        const auto& pose = p.poses._buffer[i];
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = Eigen::Quaterniond(pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z)
                         .normalized()
                         .toRotationMatrix();
        T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
        a.poses.push_back(T);
      }
    });
    const bool answered_ok = a.status && *a.status == graspd_msgs_msg_dds__GraspArray_Constants_STATUS_OK;
    if (a.status && (!answered_ok || a.has_poses)) return a;
    if (!a.status && Clock::now() > resend) {
      publish(shot);
      resend = Clock::now() + std::chrono::seconds(2);
    }
  }
  return a;
}

}  // namespace graspd::client
