#include "ros2_front_end.hpp"

#include <array>
#include <deque>
#include <set>

#include <spdlog/spdlog.h>

#include "graspd/common/endpoints.hpp"
#include "graspd/common/log_limiter.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/common/topics.hpp"
#include "graspd/common/worker.hpp"
#include "graspd/ros2/frame_assembler.hpp"
#include "graspd/ros2/names.hpp"

namespace graspd::service {

using ros2::FrameAssembler;
using ros2::InputProblem;

struct Ros2FrontEnd::Impl {
  const Ros2Config& config;
  WriteGuard guard;
  const std::string image_topic, info_topic, poses_topic, grasps_topic, arm_plans_topic;
  // The ROS 2 topics are the domain's (endpoints::ros2): ROS 2 nodes know no service name.
  dds::Reader<sensor_msgs_msg_dds__Image_> images;
  dds::Reader<sensor_msgs_msg_dds__CameraInfo_> infos;
  std::unique_ptr<dds::Reader<tf2_msgs_msg_dds__TFMessage_>> tf, tf_static;  // none with a fixed pose
  dds::Writer<geometry_msgs_msg_dds__PoseArray_> poses;
  dds::Writer<graspd_msgs_msg_dds__GraspArray_> grasps;
  dds::Writer<graspd_msgs_msg_dds__ArmPlanArray_> arm_plans;
  dds::Writer<graspd_v1_Ros2Status> status;

  FrameAssembler assembler;
  std::deque<FrameAssembler::Ready> pending;  // ready, waiting for room in the pipeline
  std::set<uint64_t> in_flight;
  uint64_t next_id = 1;

  // Counters of the Ros2Status.
  uint64_t images_received = 0, infos_received = 0, transforms_received = 0, served = 0, published = 0,
           skipped_busy = 0;
  std::array<uint64_t, 5> problems{};
  std::string last_error;

  // Rate-limited logging, per problem.
  std::array<LogLimiter, 5> log_limit{};

  Impl(const dds::Participant& p, const Ros2Config& c, dds::WaitSet& waitset, WriteGuard g)
      : config(c),
        guard(std::move(g)),
        image_topic(ros2::dds_topic(c.image_topic)),
        info_topic(ros2::dds_topic(c.camera_info_topic)),
        poses_topic(ros2::dds_topic(c.poses_topic)),
        grasps_topic(ros2::dds_topic(c.grasps_topic)),
        arm_plans_topic(ros2::dds_topic(c.arm_plans_topic)),
        images(p, endpoints::ros2(image_topic, dds::Qos::SensorData)),
        infos(p, endpoints::ros2(info_topic, dds::Qos::SensorData)),
        poses(p, endpoints::ros2(poses_topic, dds::Qos::RosDefault)),
        grasps(p, endpoints::ros2(grasps_topic, dds::Qos::RosDefault)),
        arm_plans(p, endpoints::ros2(arm_plans_topic, dds::Qos::RosDefault)),
        status(p, endpoints::ros2_status()),
        assembler(c) {
    waitset.attach(images);
    waitset.attach(infos);
    if (c.T_base_camera.empty()) {
      using TfReader = dds::Reader<tf2_msgs_msg_dds__TFMessage_>;
      tf = std::make_unique<TfReader>(p, endpoints::ros2(topics::kRosTf, dds::Qos::RosTf));
      tf_static = std::make_unique<TfReader>(p, endpoints::ros2(topics::kRosTfStatic, dds::Qos::RosStatic));
      waitset.attach(*tf);
      waitset.attach(*tf_static);
    }
    spdlog::info("ROS 2 front end: depth images on {} with {}, camera pose {}; grasps on {} and {} in frame '{}' "
                 "(arm plans on {})",
                 image_topic, info_topic,
                 c.T_base_camera.empty()
                     ? "from TF (rt/tf, rt/tf_static) for frame '" +
                           (c.camera_frame.empty() ? std::string("<image frame_id>") : c.camera_frame) + "'"
                     : std::string("fixed (ros2.T_base_camera)"),
                 poses_topic, grasps_topic, c.base_frame, arm_plans_topic);
  }

  void reject(const ros2::Stamp& stamp, const ros2::InputError& error, Clock::time_point now) {
    const auto k = static_cast<size_t>(error.problem);
    ++problems[k];
    last_error = std::string(ros2::problem_name(error.problem)) + ": " + error.message;
    const auto msg = ros2::rejection(stamp, config.base_frame, error);
    if (guard("the refusal of a ROS 2 image on " + grasps_topic, [&] { grasps.write(msg.sample()); })) ++published;
    const auto period = std::chrono::duration<double>(config.log_period_s);
    uint64_t held_back = 0;
    if (log_limit[k].allow(now, period, held_back)) {
      spdlog::warn("ROS 2 image not served ({}): {}{}", ros2::problem_name(error.problem), error.message,
                   held_back ? fmt::format(" [{} more like it in the last {} s]", held_back, config.log_period_s)
                             : std::string());
    }
  }

  uint64_t refused() const {
    uint64_t n = 0;
    for (uint64_t p : problems) n += p;
    return n;
  }

  Poll poll(Clock::time_point now, const std::function<void(const graspd_v1_DepthFrame&)>& submit) {
    Poll result;
    const uint64_t refused_before = refused();
    infos.take_each([&](const sensor_msgs_msg_dds__CameraInfo_& m) {
      ++infos_received;
      assembler.add_camera_info(ros2::CameraInfoMessage::copy_of(m));
    });
    if (tf_static) {
      tf_static->take_each(
          [&](const tf2_msgs_msg_dds__TFMessage_& m) { transforms_received += assembler.add_transforms(m, true); });
      tf->take_each(
          [&](const tf2_msgs_msg_dds__TFMessage_& m) { transforms_received += assembler.add_transforms(m, false); });
    }
    images.take_each([&](const sensor_msgs_msg_dds__Image_& m) {
      ++images_received;
      if (auto bad = assembler.add_image(ros2::ImageMessage::copy_of(m), now)) reject(bad->stamp, bad->error, now);
    });
    std::vector<FrameAssembler::Ready> ready;
    std::vector<FrameAssembler::Rejected> rejected;
    assembler.poll(now, ready, rejected);
    for (const auto& r : rejected) reject(r.stamp, r.error, now);
    for (auto& r : ready) pending.push_back(std::move(r));
    // Room in the pipeline, or one image (the newest) waiting for it.
    const auto capacity = static_cast<size_t>(config.max_in_flight);
    const size_t room = capacity - std::min(in_flight.size(), capacity);
    while (pending.size() > std::max<size_t>(room, 1)) {
      pending.pop_front();
      ++skipped_busy;
    }
    while (!pending.empty() && in_flight.size() < capacity) {
      auto r = std::move(pending.front());
      pending.pop_front();
      const ros2::Stamp stamp = r.image.stamp;
      const uint64_t id = kRequestIdBit | next_id++;
      auto frame = ros2::to_depth_frame(std::move(r.image), r.info, r.T_base_camera, id, image_topic);
      if (!frame) {
        reject(stamp, frame.error(), now);
        continue;
      }
      in_flight.insert(id);
      ++served;
      ++result.submitted;
      submit(frame->sample());
    }
    result.rejected = refused() - refused_before;
    return result;
  }

  bool publish(const graspd_v3_GraspResult& r) {
    in_flight.erase(r.request_id);
    bool ok = true;
    if (r.status == graspd_v2_STATUS_OK) {
      const auto poses_msg = ros2::to_pose_array(r, config.base_frame);
      ok = guard(poses_topic, [&] { poses.write(poses_msg.sample()); });
    }
    const auto grasps_msg = ros2::to_grasp_array(r, config.base_frame);
    ok = guard(grasps_topic, [&] { grasps.write(grasps_msg.sample()); }) && ok;
    if (ok) ++published;
    return ok;
  }

  bool publish_arm_plans(const graspd_v1_ArmPlanResult& a) {
    const auto msg = ros2::to_arm_plan_array(a, config.base_frame);
    return guard(arm_plans_topic, [&] { arm_plans.write(msg.sample()); });
  }

  void publish_status() {
    graspd_v1_Ros2Status s{};
    const std::string transform_source = config.T_base_camera.empty() ? "tf" : "static";
    s.header = {now_stamp(), wire::lend(config.base_frame)};
    s.image_topic = wire::lend(image_topic);
    s.camera_info_topic = wire::lend(info_topic);
    s.poses_topic = wire::lend(poses_topic);
    s.grasps_topic = wire::lend(grasps_topic);
    s.base_frame = wire::lend(config.base_frame);
    s.transform_source = wire::lend(transform_source);
    s.image_writers = images.matched();
    s.images_received = images_received;
    s.camera_infos_received = infos_received;
    s.transforms_received = transforms_received;
    s.images_served = served;
    s.results_published = published;
    s.skipped_busy = skipped_busy;
    s.no_camera_info = problems[static_cast<size_t>(InputProblem::NoCameraInfo)];
    s.no_transform = problems[static_cast<size_t>(InputProblem::NoTransform)];
    s.unsupported_encoding = problems[static_cast<size_t>(InputProblem::UnsupportedEncoding)];
    s.size_mismatch = problems[static_cast<size_t>(InputProblem::SizeMismatch)];
    s.invalid_camera_info = problems[static_cast<size_t>(InputProblem::InvalidCameraInfo)];
    s.last_error = wire::lend(last_error);
    guard(std::string("the status on ") + topics::kRos2Status, [&] { status.write(s); });
  }
};

Ros2FrontEnd::Ros2FrontEnd(const dds::Participant& participant, const Ros2Config& config, dds::WaitSet& waitset,
                           WriteGuard guard)
    : impl_(std::make_unique<Impl>(participant, config, waitset, std::move(guard))) {}
Ros2FrontEnd::~Ros2FrontEnd() = default;
Ros2FrontEnd::Poll Ros2FrontEnd::poll(Clock::time_point now,
                                      const std::function<void(const graspd_v1_DepthFrame&)>& submit) {
  return impl_->poll(now, submit);
}
bool Ros2FrontEnd::owns(uint64_t request_id) const { return impl_->in_flight.count(request_id) > 0; }
bool Ros2FrontEnd::publish(const graspd_v3_GraspResult& result) { return impl_->publish(result); }
void Ros2FrontEnd::publish_status() { impl_->publish_status(); }
bool Ros2FrontEnd::publish_arm_plans(const graspd_v1_ArmPlanResult& plans) { return impl_->publish_arm_plans(plans); }

}  // namespace graspd::service
