#pragma once
/// @file
/// The daemon's ROS 2 front end (ros2.enabled): reads a ROS 2 camera's depth image and
/// camera_info, and TF, on rt/ topics; hands each image it can serve to the pipeline as a
/// DepthFrame; publishes each answer as geometry_msgs/PoseArray and graspd_msgs/GraspArray (and,
/// with arm planning, its plans as graspd_msgs/ArmPlanArray).
/// Images it cannot serve are answered with a GraspArray error, counted and logged (rate-limited).

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "graspd/common/dds.hpp"
#include "graspd/ros2/config.hpp"

namespace graspd::service {

class Ros2FrontEnd {
 public:
  using Clock = std::chrono::steady_clock;
  /// Request ids of images from ROS 2 have this bit set; native clients must keep it clear.
  static constexpr uint64_t kRequestIdBit = uint64_t{1} << 63;

  /// Runs one write and says whether it succeeded: the daemon's, which counts and logs a failure
  /// and never lets it escape.
  using WriteGuard = std::function<bool(const std::string& what, const std::function<void()>& write)>;

  /// Opens the rt/ readers and writers and attaches the readers to the daemon's wait set. Every
  /// write of the front end goes through `guard`.
  Ros2FrontEnd(const dds::Participant& participant, const Ros2Config& config, dds::WaitSet& waitset,
               WriteGuard guard);
  ~Ros2FrontEnd();

  /// What one poll did.
  struct Poll {
    size_t submitted = 0;  ///< images handed to the pipeline
    size_t rejected = 0;   ///< images answered with an error by the front end itself
  };
  /// Takes what arrived and calls submit(frame) for every image to serve now (at most
  /// ros2.max_in_flight at a time; a newer image replaces one waiting for room).
  Poll poll(Clock::time_point now, const std::function<void(const graspd_v1_DepthFrame&)>& submit);

  /// Whether a request in flight came from this front end.
  bool owns(uint64_t request_id) const;

  /// Publishes the answer to one of its requests (owns(result.request_id)); false when a write
  /// failed.
  bool publish(const graspd_v3_GraspResult& result);

  /// Publishes the arm plans of one of its requests (request id with kRequestIdBit) as a
  /// graspd_msgs/ArmPlanArray on rt/<ros2.arm_plans_topic>; false when the write failed.
  bool publish_arm_plans(const graspd_v1_ArmPlanResult& plans);

  /// Publishes the Ros2Status.
  void publish_status();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::service
