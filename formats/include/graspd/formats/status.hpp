#pragma once
/// @file
/// The service's status as a user reads it (graspctl status): its workers, counters, ROS 2 front
/// end and delivery, and the maps it keeps over each stream's frames.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace graspd::formats {

struct WorkerInfo {
  std::string name, state;
  int pid = 0;
  uint32_t restarts = 0;
  uint64_t frames_served = 0, errors = 0;
  double latency_p50_ms = 0, latency_p99_ms = 0;
  // Where it runs (graspd/v1/workers; empty origin when that did not arrive):
  std::string origin;            ///< "local" (started by the daemon) or "remote" (joined by its heartbeats)
  std::string host;              ///< "" while no remote worker has joined
  uint32_t in_flight = 0;        ///< inference: requests assigned to it and not yet answered
  bool lost = false;             ///< remote: its heartbeats stopped (it is not restarted from the daemon)
  double heartbeat_age_s = -1;   ///< since its last heartbeat; -1 before the first
};

/// What the daemon could not publish (graspd/v1/delivery_status): failed DDS writes.
struct DeliveryInfo {
  uint64_t write_errors = 0;         ///< failed writes on any of graspd's writers
  uint64_t results_undelivered = 0;  ///< answers to requests among them
  std::string last_error;            ///< the newest, with the topic and Cyclone's code
};

/// The ROS 2 front end's counters (graspd/v1/ros2_status), when the daemon runs it.
struct Ros2Info {
  std::string image_topic, camera_info_topic, poses_topic, grasps_topic;  ///< DDS names (rt/...)
  std::string base_frame, transform_source;                               ///< "tf" or "static"
  uint32_t image_writers = 0;
  uint64_t images_received = 0, camera_infos_received = 0, transforms_received = 0;
  uint64_t images_served = 0, results_published = 0, skipped_busy = 0;
  uint64_t no_camera_info = 0, no_transform = 0, unsupported_encoding = 0, size_mismatch = 0,
           invalid_camera_info = 0;
  std::string last_error;
};

/// One stream's map, kept over its frames (perception.map kept).
struct StreamMap {
  std::string stream_id;
  uint32_t frames = 0;     ///< fused since it was started or cleared
  uint64_t voxels = 0;     ///< leaves, free and occupied
  double age_s = 0;        ///< since the newest frame fused
  double resolution = 0;   ///< m
};

/// What a map request can ask.
enum class MapAction { Status, Clear, Save };

/// graspd's answer to a map request.
struct MapAnswer {
  std::string mode;              ///< perception.map: "frame" (nothing kept) or "kept"
  std::vector<StreamMap> maps;   ///< Status: every stream's; Clear, Save: the stream's, as it was
  std::vector<uint8_t> octree;   ///< Save: an OctoMap .bt file
};

struct StatusInfo {
  std::string version;
  double uptime_s = 0;
  bool ready = false;
  std::vector<WorkerInfo> workers;
  uint64_t requests_received = 0, results_ok = 0, results_error = 0;
  uint32_t in_flight = 0;
  double latency_p50_ms = 0, latency_p99_ms = 0;
  std::string proposer, model;
  std::optional<Ros2Info> ros2;  ///< present when the daemon runs its ROS 2 front end
  std::optional<DeliveryInfo> delivery;  ///< present once the daemon's DeliveryStatus arrived
  std::string daemon_host;               ///< from graspd/v1/workers ("" when it did not arrive)
  int daemon_pid = 0;
};

}  // namespace graspd::formats
