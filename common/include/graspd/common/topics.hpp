#pragma once
/// @file
/// The one place that names graspd's DDS topics (QoS per topic: idl/graspd.idl).

#include <cstdint>
#include <cstdio>
#include <string>

namespace graspd::topics {

// Public, owned by the daemon.
inline constexpr const char* kDepthFrame = "graspd/v1/depth_frame";
inline constexpr const char* kGraspResult = "graspd/v1/grasp_result";
/// The same answers as v2::GraspResult: a status that can say "skipped", and the arm plans inside.
inline constexpr const char* kGraspResultV2 = "graspd/v2/grasp_result";
/// The same answers as v3::GraspResult: v2's, and how each grasp was chosen for the arm, and notes.
inline constexpr const char* kGraspResultV3 = "graspd/v3/grasp_result";
/// The maps kept over frames (perception.map kept): status, clear, save.
inline constexpr const char* kMapRequest = "graspd/v2/map_request";
inline constexpr const char* kMapReply = "graspd/v2/map_reply";
inline constexpr const char* kArmPlans = "graspd/v1/arm_plans";  ///< with planner.arm.enabled
inline constexpr const char* kJointState = "graspd/v1/joint_state";
inline constexpr const char* kServiceStatus = "graspd/v1/service_status";
inline constexpr const char* kRos2Status = "graspd/v1/ros2_status";
inline constexpr const char* kDeliveryStatus = "graspd/v1/delivery_status";
inline constexpr const char* kWorkerPlaces = "graspd/v1/workers";  ///< where each worker runs

// ROS 2 (rmw_cyclonedds maps the ROS topic /x to the DDS topic rt/x); the camera topics and the
// result topics are configured (ros2.*), the TF topics are fixed by ROS.
inline constexpr const char* kRosTopicPrefix = "rt";
inline constexpr const char* kRosTf = "rt/tf";
inline constexpr const char* kRosTfStatic = "rt/tf_static";

// Internal, between the daemon and its workers.
inline constexpr const char* kWorkerFrame = "graspd/v1/internal/frame";
/// Each inference worker reads its prepared frames on a topic of its own: this, "/", and its
/// instance (prepared_frame_topic).
inline constexpr const char* kPreparedFrame = "graspd/v1/internal/prepared_frame";
inline constexpr const char* kCollisionMap = "graspd/v1/internal/collision_map";
inline constexpr const char* kCandidates = "graspd/v1/internal/candidates";
inline constexpr const char* kWorkerResult = "graspd/v1/internal/worker_result";
inline constexpr const char* kWorkerJointState = "graspd/v1/internal/joint_state";
inline constexpr const char* kWorkerMapRequest = "graspd/v1/internal/map_request";
inline constexpr const char* kWorkerMapReply = "graspd/v1/internal/map_reply";
inline constexpr const char* kStageEvent = "graspd/v1/internal/stage_event";
inline constexpr const char* kHeartbeat = "graspd/v1/internal/heartbeat";

// Simulation only, between a benchmark and graspd-mockrobot --serve (graspd never reads them).
inline constexpr const char* kSceneCommand = "graspd/v1/sim/scene_command";
inline constexpr const char* kSceneState = "graspd/v1/sim/scene_state";
inline constexpr const char* kExecuteGrasp = "graspd/v1/sim/execute_grasp";
inline constexpr const char* kExecutionResult = "graspd/v1/sim/execution_result";

/// The prepared-frame topic of the inference worker `instance` (Heartbeat.instance):
/// "graspd/v1/internal/prepared_frame/00c0ffee00c0ffee".
inline std::string prepared_frame_topic(uint64_t instance) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(instance));
  return std::string(kPreparedFrame) + "/" + hex;
}

}  // namespace graspd::topics
