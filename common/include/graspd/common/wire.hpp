#pragma once
/// @file
/// The generated IDL types (C99, from idl/graspd.idl and idl/ros2.idl) and the glue that lets the C++ DDS layer
/// use them: a descriptor per type, and helpers that lend C++ memory to a sample for writing.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "graspd.h"
#include "graspd/common/stages.hpp"
#include "ros2.h"

namespace graspd::wire {

/// Maps a generated type to its topic descriptor.
template <class T>
struct TopicTraits;

#define GRASPD_WIRE_TYPE(T)                                                   \
  template <>                                                                 \
  struct TopicTraits<T> {                                                     \
    static const dds_topic_descriptor_t* descriptor() { return &T##_desc; }   \
  };

GRASPD_WIRE_TYPE(graspd_v1_DepthFrame)
GRASPD_WIRE_TYPE(graspd_v1_GraspResult)
GRASPD_WIRE_TYPE(graspd_v2_GraspResult)
GRASPD_WIRE_TYPE(graspd_v3_GraspResult)
GRASPD_WIRE_TYPE(graspd_v2_MapRequest)
GRASPD_WIRE_TYPE(graspd_v2_MapReply)
GRASPD_WIRE_TYPE(graspd_v1_ArmPlanResult)
GRASPD_WIRE_TYPE(graspd_v1_JointState)
GRASPD_WIRE_TYPE(graspd_v1_ServiceStatus)
GRASPD_WIRE_TYPE(graspd_v1_Ros2Status)
GRASPD_WIRE_TYPE(graspd_v1_DeliveryStatus)
GRASPD_WIRE_TYPE(graspd_v1_WorkerPlaces)
GRASPD_WIRE_TYPE(graspd_v1_WorkerFrame)
GRASPD_WIRE_TYPE(graspd_v1_PreparedFrame)
GRASPD_WIRE_TYPE(graspd_v1_CollisionMap)
GRASPD_WIRE_TYPE(graspd_v1_GraspCandidates)
GRASPD_WIRE_TYPE(graspd_v1_StageEvent)
GRASPD_WIRE_TYPE(graspd_v1_Heartbeat)
GRASPD_WIRE_TYPE(graspd_v1_sim_SceneCommand)
GRASPD_WIRE_TYPE(graspd_v1_sim_SceneState)
GRASPD_WIRE_TYPE(graspd_v1_sim_ExecuteGrasp)
GRASPD_WIRE_TYPE(graspd_v1_sim_ExecutionResult)
GRASPD_WIRE_TYPE(sensor_msgs_msg_dds__Image_)
GRASPD_WIRE_TYPE(sensor_msgs_msg_dds__CameraInfo_)
GRASPD_WIRE_TYPE(sensor_msgs_msg_dds__JointState_)
GRASPD_WIRE_TYPE(tf2_msgs_msg_dds__TFMessage_)
GRASPD_WIRE_TYPE(geometry_msgs_msg_dds__PoseArray_)
GRASPD_WIRE_TYPE(graspd_msgs_msg_dds__GraspArray_)
GRASPD_WIRE_TYPE(graspd_msgs_msg_dds__ArmPlanArray_)
#undef GRASPD_WIRE_TYPE

/// Lends a std::string to a sample field; the string must outlive the write (write copies).
inline char* lend(const std::string& s) { return const_cast<char*>(s.c_str()); }

/// Lends a vector's memory to a sequence field; the vector must outlive the write.
template <class Seq, class V>
void lend(Seq& seq, const std::vector<V>& v) {
  seq._buffer = const_cast<V*>(v.data());
  seq._length = static_cast<uint32_t>(v.size());
  seq._maximum = static_cast<uint32_t>(v.size());
  seq._release = false;
}

/// Lends n elements at ptr to a sequence field; the memory must outlive the write.
template <class Seq, class V>
void lend(Seq& seq, const V* ptr, size_t n) {
  seq._buffer = const_cast<V*>(ptr);
  seq._length = static_cast<uint32_t>(n);
  seq._maximum = static_cast<uint32_t>(n);
  seq._release = false;
}

/// Copies a sequence's elements into a vector.
template <class V, class Seq>
std::vector<V> to_vector(const Seq& seq) {
  return std::vector<V>(seq._buffer, seq._buffer + seq._length);
}

/// The wire name of a result status ("ok", "invalid_frame", ..., "skipped"), as clients and JSON show it.
inline const char* result_status_name(graspd_v2_ResultStatus s) {
  switch (s) {
    case graspd_v2_STATUS_OK: return "ok";
    case graspd_v2_STATUS_INVALID_FRAME: return "invalid_frame";
    case graspd_v2_STATUS_UNAVAILABLE: return "unavailable";
    case graspd_v2_STATUS_WORKER_FAILED: return "worker_failed";
    case graspd_v2_STATUS_TIMEOUT: return "timeout";
    case graspd_v2_STATUS_INTERNAL_ERROR: return "internal_error";
    case graspd_v2_STATUS_SKIPPED: return "skipped";
  }
  return "unknown";
}

/// The status a v1 reader is told. v1's enum is published and has no "skipped": a skipped frame is
/// "unavailable" to it (the service could not take that frame; the newer one is served), and the
/// message, which starts "skipped:", says why.
inline graspd_v1_ResultStatus to_v1(graspd_v2_ResultStatus s) {
  switch (s) {
    case graspd_v2_STATUS_OK: return graspd_v1_STATUS_OK;
    case graspd_v2_STATUS_INVALID_FRAME: return graspd_v1_STATUS_INVALID_FRAME;
    case graspd_v2_STATUS_UNAVAILABLE: return graspd_v1_STATUS_UNAVAILABLE;
    case graspd_v2_STATUS_WORKER_FAILED: return graspd_v1_STATUS_WORKER_FAILED;
    case graspd_v2_STATUS_TIMEOUT: return graspd_v1_STATUS_TIMEOUT;
    case graspd_v2_STATUS_INTERNAL_ERROR: return graspd_v1_STATUS_INTERNAL_ERROR;
    case graspd_v2_STATUS_SKIPPED: return graspd_v1_STATUS_UNAVAILABLE;
  }
  return graspd_v1_STATUS_INTERNAL_ERROR;
}

/// The v1 sample of a v3 result: the same header, grasps and timings (borrowed: `r` must outlive
/// the write), the status as to_v1 tells it, no arm plans (v1 has them on graspd/v1/arm_plans).
inline graspd_v1_GraspResult to_v1(const graspd_v3_GraspResult& r) {
  graspd_v1_GraspResult v1{};
  v1.header = r.header;
  v1.request_id = r.request_id;
  v1.status = to_v1(r.status);
  v1.message = r.message;
  v1.grasps = r.grasps;
  v1.grasps._release = false;
  v1.timings = r.timings;
  v1.timings._release = false;
  return v1;
}

/// The v2 sample of a v3 result: all but its choices and notes (borrowed, as to_v1's).
inline graspd_v2_GraspResult to_v2(const graspd_v3_GraspResult& r) {
  graspd_v2_GraspResult v2{};
  v2.header = r.header;
  v2.request_id = r.request_id;
  v2.status = r.status;
  v2.message = r.message;
  v2.grasps = r.grasps;
  v2.grasps._release = false;
  v2.timings = r.timings;
  v2.timings._release = false;
  v2.arm = r.arm;
  v2.arm._release = false;
  return v2;
}

/// The name of a worker state ("starting", "running", "restarting", "stopped").
inline const char* worker_state_name(graspd_v1_WorkerState s) {
  switch (s) {
    case graspd_v1_WORKER_STARTING: return "starting";
    case graspd_v1_WORKER_RUNNING: return "running";
    case graspd_v1_WORKER_RESTARTING: return "restarting";
    case graspd_v1_WORKER_STOPPED: return "stopped";
  }
  return "unknown";
}

/// A null-safe view of a generated string field.
inline std::string to_string(const char* s) { return s ? std::string(s) : std::string(); }

/// A worker kind on the internal topics (StageEvent).
inline graspd_v1_WorkerKind to_wire(Worker w) {
  switch (w) {
    case Worker::Perception: return graspd_v1_WORKER_PERCEPTION;
    case Worker::Inference: return graspd_v1_WORKER_INFERENCE;
    case Worker::Planner: return graspd_v1_WORKER_PLANNER;
  }
  return graspd_v1_WORKER_PERCEPTION;
}

/// The worker a StageEvent names; none for a literal this build does not know.
inline std::optional<Worker> from_wire(graspd_v1_WorkerKind w) {
  switch (w) {
    case graspd_v1_WORKER_PERCEPTION: return Worker::Perception;
    case graspd_v1_WORKER_INFERENCE: return Worker::Inference;
    case graspd_v1_WORKER_PLANNER: return Worker::Planner;
  }
  return std::nullopt;
}

}  // namespace graspd::wire
