#pragma once
/// @file
/// graspd's endpoints in one place: for each topic its name (topics.hpp), its scope and the QoS of
/// its writers and readers (docs/service.md "Topics"). A Writer or Reader made from one of these
/// owns its topic: `dds::Writer<graspd_v1_GraspResult> results(participant, endpoints::grasp_result(256));`

#include "graspd/common/dds.hpp"
#include "graspd/common/topics.hpp"

namespace graspd::endpoints {

using dds::EndpointSpec;
using dds::Qos;

// Public: clients → graspd.
inline EndpointSpec depth_frame() { return {topics::kDepthFrame, Qos::Reliable}; }
/// graspd reads joint states as ROS 2's default publisher writes them (keep-last 10).
inline EndpointSpec joint_state_reader() { return {topics::kJointState, Qos::RosDefault}; }
inline EndpointSpec joint_state_writer() { return {topics::kJointState, Qos::Reliable}; }
inline EndpointSpec map_request() { return {topics::kMapRequest, Qos::Reliable}; }

// Public: graspd → clients. `history`: results kept for a reader that has not acknowledged them
// (service.result_history; 0 for readers).
inline EndpointSpec grasp_result(int history = 0) {
  return {topics::kGraspResult, Qos::Reliable, dds::Scope::Service, history};
}
inline EndpointSpec grasp_result_v2(int history = 0) {
  return {topics::kGraspResultV2, Qos::Reliable, dds::Scope::Service, history};
}
inline EndpointSpec grasp_result_v3(int history = 0) {
  return {topics::kGraspResultV3, Qos::Reliable, dds::Scope::Service, history};
}
inline EndpointSpec arm_plans(int history = 0) {
  return {topics::kArmPlans, Qos::Reliable, dds::Scope::Service, history};
}
inline EndpointSpec map_reply(int history = 0) {
  return {topics::kMapReply, Qos::Reliable, dds::Scope::Service, history};
}
inline EndpointSpec service_status() { return {topics::kServiceStatus, Qos::Latest}; }
inline EndpointSpec delivery_status() { return {topics::kDeliveryStatus, Qos::Latest}; }
inline EndpointSpec ros2_status() { return {topics::kRos2Status, Qos::Latest}; }
inline EndpointSpec worker_places() { return {topics::kWorkerPlaces, Qos::Latest}; }
/// The places other daemons of the service publish: a daemon reads those of the others only.
inline EndpointSpec other_daemons_places() {
  return {topics::kWorkerPlaces, Qos::Latest, dds::Scope::Service, 0, dds::Senders::OthersOnly};
}

// Internal: between the daemon and its workers.
inline EndpointSpec worker_frame() { return {topics::kWorkerFrame, Qos::Reliable}; }
inline EndpointSpec worker_result() { return {topics::kWorkerResult, Qos::Reliable}; }
inline EndpointSpec stage_event() { return {topics::kStageEvent, Qos::Reliable}; }
inline EndpointSpec heartbeat() { return {topics::kHeartbeat, Qos::Heartbeat}; }
inline EndpointSpec worker_joint_state() { return {topics::kWorkerJointState, Qos::Latest}; }
inline EndpointSpec worker_map_request() { return {topics::kWorkerMapRequest, Qos::Reliable}; }
inline EndpointSpec worker_map_reply() { return {topics::kWorkerMapReply, Qos::Reliable}; }
/// The prepared frames of the inference worker `instance`, on its own topic.
inline EndpointSpec prepared_frame(uint64_t instance) { return {topics::prepared_frame_topic(instance), Qos::Reliable}; }
inline EndpointSpec collision_map() { return {topics::kCollisionMap, Qos::Reliable}; }
inline EndpointSpec candidates() { return {topics::kCandidates, Qos::Reliable}; }

// Simulation only: between a benchmark and graspd-mockrobot --serve.
inline EndpointSpec scene_command() { return {topics::kSceneCommand, Qos::Reliable}; }
inline EndpointSpec scene_state() { return {topics::kSceneState, Qos::Reliable}; }
inline EndpointSpec execute_grasp() { return {topics::kExecuteGrasp, Qos::Reliable}; }
inline EndpointSpec execution_result() { return {topics::kExecutionResult, Qos::Reliable}; }

/// A ROS 2 topic (rt/...): the domain's, as ROS 2 nodes know no service name.
inline EndpointSpec ros2(const std::string& dds_topic, Qos qos) { return {dds_topic, qos, dds::Scope::Domain}; }

}  // namespace graspd::endpoints
