#pragma once
/// @file
/// The graspd client library: connect to a domain, send a depth frame and wait for its result,
/// watch results, read the service status. It knows the IDL and nothing of the workers.

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <tl/expected.hpp>

#include "graspd/common/geometry.hpp"
#include "graspd/common/grasp.hpp"

namespace octomap {
class OcTree;
}

namespace graspd::client {

/// The camera of a frame (the camera file of README.md "Using the service").
struct CameraInfo {
  int width = 0, height = 0;
  std::array<double, 9> k{};
  std::vector<double> d;
  std::string distortion_model = "plumb_bob";
  double depth_unit = 0.001;  ///< metres per unit of a 16-bit image
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
};

/// The camera of a frame from a pinhole model (no distortion) and its pose in the base frame.
CameraInfo camera_info(const PinholeCamera& camera, const Eigen::Isometry3d& T_base_camera);

/// One frame to send. depth is CV_16UC1 (millimetres) or CV_32FC1 (metres).
struct DepthRequest {
  cv::Mat depth;
  CameraInfo camera;
  std::optional<cv::Rect> target_box;
  cv::Mat1b target_mask;  ///< empty = none; else non-zero = target
  std::string stream_id;
  std::string frame_id = "camera_optical_frame";
};

/// The answer to one request.
/// A joint trajectory of an arm plan (trajectory_msgs/JointTrajectory's content).
struct TrajectoryInfo {
  struct Point {
    double time = 0;  ///< s from the trajectory's start
    std::vector<double> positions, velocities;
  };
  std::vector<std::string> joint_names;
  std::vector<Point> points;
};

/// The arm's motion for one grasp of a result (graspd/v1/arm_plans, planner.arm.enabled).
struct ArmPlanInfo {
  uint32_t grasp = 0;  ///< index into Result::grasps
  std::string status;  ///< "planned", "start_invalid", "out_of_reach", "no_ik", "grasp_collides",
                       ///< "approach_blocked", "lift_blocked", "no_path"
  std::string reason;  ///< why not, for a person
  double planning_ms = 0;
  TrajectoryInfo to_pregrasp, approach, lift;  ///< planned: the three parts, each from rest to rest
  bool reachable() const { return status == "planned"; }
};

struct ArmPlans {
  std::string robot;                     ///< the robot description planned for
  std::vector<std::string> joint_names;  ///< of the planning group
  std::vector<double> start;             ///< the posture planned from
  std::vector<ArmPlanInfo> plans;        ///< one per grasp planned
};

/// How graspd chose a grasp's orientation for the arm (planner.arm.enabled): the contacts are the
/// proposer's, the grasp's pose is turned `turn` rad about its closing axis from the proposer's,
/// and the arm takes it as it is or turned 180 deg about the approach (`flipped`, the same grasp for
/// a parallel jaw).
struct GraspChoice {
  uint32_t tried = 0;  ///< orientations the arm was planned for; 0: not planned
  double turn = 0;
  bool flipped = false;
};

struct Result {
  uint64_t request_id = 0;
  bool ok = false;
  /// "ok", "invalid_frame", "unavailable", "worker_failed", "timeout", "internal_error", "skipped"
  std::string status;
  std::string message;  ///< what went wrong (empty when ok)
  std::vector<GraspProposal> grasps;  ///< best first
  std::vector<std::pair<std::string, double>> timings_ms;
  /// With the service's arm planning on: the arm's plans for the best grasps.
  std::optional<ArmPlans> arm;
  /// With the arm: one per grasp, in the grasps' order.
  std::vector<GraspChoice> choices;
  /// What graspd noted about the frame beside its grasps (why it was not fused into its stream's
  /// map, ...).
  std::vector<std::string> notes;
};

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

class Client {
 public:
  /// Joins `domain_id` (config_xml: Cyclone XML; empty = graspd's built-in loopback config) and
  /// talks to the graspd of `service` there ("" = the unnamed service; graspd --service).
  /// @throws dds::Error when `service` is not a valid service name
  explicit Client(uint32_t domain_id, const std::string& config_xml = "", const std::string& service = "");
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  /// Waits until a daemon reports ready and both our endpoints are matched with it.
  tl::expected<StatusInfo, std::string> wait_ready(std::chrono::duration<double> timeout);
  /// Publishes the robot's joint positions (graspd/v1/joint_state): with the service's arm planning
  /// on, the arm is planned from the newest one when it names every joint of its planning group
  /// and is fresh (planner.arm.joint_state_max_age_s), else from the home posture.
  /// @throws std::invalid_argument when names and positions differ in number
  void send_joint_state(const std::vector<std::string>& names, const std::vector<double>& positions);
  /// Sends a frame without waiting; returns its request id.
  /// @throws std::runtime_error when Cyclone cannot publish it: this client's writer already holds
  ///         4 MiB (about six frames) that graspd has not acknowledged, and graspd acknowledged
  ///         none of them for a second (dds.hpp, Qos::Reliable). The frame was not sent.
  uint64_t send(const DepthRequest& request);
  /// Sends a frame under a request id of another client's (reserve_request_id) and returns it:
  /// a camera publishing on behalf of that client, which then waits for the result.
  /// @throws std::runtime_error as send above
  uint64_t send(const DepthRequest& request, uint64_t request_id);
  /// A request id of this client's sequence for a frame someone else sends (see send above);
  /// wait_result accepts it like one of its own.
  uint64_t reserve_request_id();
  /// Waits for the result of a request sent with send().
  tl::expected<Result, std::string> wait_result(uint64_t request_id, std::chrono::duration<double> timeout);
  /// wait_ready, send, wait_result, within one timeout. The error string is for the user (a frame
  /// send could not publish is one too: request never throws for it).
  tl::expected<Result, std::string> request(const DepthRequest& request, std::chrono::duration<double> timeout);
  /// Why request() got no answer from graspd, in the terms of a result's status.
  struct NoAnswer {
    std::string status;      ///< "unavailable" (graspd not ready, or the frame not sent) or "timeout"
    std::string message;     ///< for the user
    uint64_t request_id = 0; ///< the frame's, when it was sent
  };
  /// request(), with the reason there is no answer as a status.
  tl::expected<Result, NoAnswer> request_or_why(const DepthRequest& request, std::chrono::duration<double> timeout);
  /// The latest service status, waiting up to the timeout for one; with `fresh`, one published
  /// after this call began (the daemon publishes every service.status_period_s).
  tl::expected<StatusInfo, std::string> status(std::chrono::duration<double> timeout, bool fresh = false);
  /// Calls fn for every result published (any client's) until fn returns false or stop() is true.
  void watch(const std::function<bool(const Result&)>& fn, const std::function<bool()>& stop);
  /// Asks graspd about the maps it keeps over each stream's frames (graspd/v2/map_request): their
  /// status, to clear one (`stream_id` "": every stream's), or to save one. The error says why
  /// graspd did not do it (no map of that stream, no planner running) or that no answer came.
  tl::expected<MapAnswer, std::string> map(MapAction action, const std::string& stream_id,
                                           std::chrono::duration<double> timeout);
  /// One stream's kept map as an OctoMap (map(MapAction::Save), read_octree): for the overlay.
  tl::expected<std::unique_ptr<octomap::OcTree>, std::string> saved_map(const std::string& stream_id,
                                                                        std::chrono::duration<double> timeout);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::client
