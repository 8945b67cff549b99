#include "native_request.hpp"

#include <unistd.h>

#include <chrono>
#include <iostream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "camera_files.hpp"
#include "exit_codes.hpp"
#include "graspdPubSubTypes.h"
#include "shutdown.hpp"
#include "wire.hpp"

namespace graspd::fastdds {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;
namespace v1 = graspd::v1;

// The public topics of idl/graspd.idl.
constexpr const char* kDepthFrameTopic = "graspd/v1/depth_frame";
constexpr const char* kGraspResultTopic = "graspd/v1/grasp_result";
constexpr const char* kServiceStatusTopic = "graspd/v1/service_status";

// Once graspd's endpoints matched ours, how long and how often the frame writer heartbeats before
// it writes: long enough for our writer's discovery data to reach graspd (a few ms on loopback).
constexpr auto kHeartbeatSettle = std::chrono::milliseconds(100);
constexpr auto kHeartbeatInterval = std::chrono::milliseconds(10);

const char* worker_state_name(v1::WorkerState s) {
  switch (s) {
    case v1::WORKER_STARTING:
      return "starting";
    case v1::WORKER_RUNNING:
      return "running";
    case v1::WORKER_RESTARTING:
      return "restarting";
    case v1::WORKER_STOPPED:
      return "stopped";
  }
  return "unknown";
}

const char* status_name(v1::ResultStatus s) {
  switch (s) {
    case v1::STATUS_OK:
      return "ok";
    case v1::STATUS_INVALID_FRAME:
      return "invalid_frame";
    case v1::STATUS_UNAVAILABLE:
      return "unavailable";
    case v1::STATUS_WORKER_FAILED:
      return "worker_failed";
    case v1::STATUS_TIMEOUT:
      return "timeout";
    case v1::STATUS_INTERNAL_ERROR:
      return "internal_error";
  }
  return "unknown";
}

v1::DepthFrame make_frame(const CameraFile& camera, DepthImage depth, uint64_t request_id) {
  const Stamp now = now_stamp();
  v1::DepthFrame f;
  f.header().stamp().sec(now.sec);
  f.header().stamp().nanosec(now.nanosec);
  f.header().frame_id("camera_optical_frame");
  f.request_id(request_id);
  f.stream_id("");
  f.camera().width(camera.width);
  f.camera().height(camera.height);
  f.camera().k(camera.k);
  f.camera().distortion_model(camera.distortion_model);
  f.camera().d(camera.d);
  f.T_base_camera(camera.T_base_camera);
  f.height(depth.height);
  f.width(depth.width);
  f.encoding(depth.encoding);
  f.is_bigendian(0);
  f.step(depth.step);
  f.data(std::move(depth.data));
  f.target().kind(v1::TARGET_NONE);
  return f;
}

/// The keys and their order of graspctl's result_to_json (formats/src/files.cpp).
json result_json(const v1::GraspResult& r) {
  json grasps = json::array();
  for (const auto& g : r.grasps()) {
    grasps.push_back({{"position", point_json(g.pose_base().position())},
                      {"orientation", quaternion_wxyz_json(g.pose_base().orientation())},
                      {"width", g.width()},
                      {"confidence", g.confidence()},
                      {"contact", point_json(g.contact_base())},
                      {"pixel", {g.pixel_u(), g.pixel_v()}},
                      {"position_camera", point_json(g.pose_camera().position())},
                      {"orientation_camera", quaternion_wxyz_json(g.pose_camera().orientation())},
                      {"contact_camera", point_json(g.contact_camera())},
                      {"collision_free", g.collision_free()}});
  }
  json timing = json::object();
  for (const auto& t : r.timings()) timing[t.stage()] = t.ms();
  const bool ok = r.status() == v1::STATUS_OK;
  return {{"status", ok ? "ok" : "error"}, {"error", r.message()}, {"error_code", status_name(r.status())},
          {"request_id", r.request_id()},  {"grasps", grasps},     {"timing_ms", timing}};
}

}  // namespace

uint64_t default_request_id() { return (static_cast<uint64_t>(getpid()) << 32) | 1u; }

int run_native(const NativeOptions& o) {
  auto files = read_request_files(o.camera_file, o.depth_file);
  if (!files) {
    spdlog::error("{}", files.error());
    return kExitBadInput;
  }
  const uint64_t request_id = o.request_id != 0 ? o.request_id : default_request_id();
  const auto deadline = deadline_after(o.timeout_s);

  Participant participant(o.domain, o.transport, o.service);
  auto frame_qos = writer_qos(dds::RELIABLE_RELIABILITY_QOS, dds::VOLATILE_DURABILITY_QOS, dds::KEEP_ALL_HISTORY_QOS);
  enable_heartbeat_on_demand(frame_qos);
  auto* frames = participant.writer(participant.topic<v1::DepthFramePubSubType>(kDepthFrameTopic), frame_qos);
  auto* results = participant.reader(
      participant.topic<v1::GraspResultPubSubType>(kGraspResultTopic),
      reader_qos(dds::RELIABLE_RELIABILITY_QOS, dds::VOLATILE_DURABILITY_QOS, dds::KEEP_ALL_HISTORY_QOS));
  auto* statuses = participant.reader(
      participant.topic<v1::ServiceStatusPubSubType>(kServiceStatusTopic),
      reader_qos(dds::RELIABLE_RELIABILITY_QOS, dds::TRANSIENT_LOCAL_DURABILITY_QOS, dds::KEEP_LAST_HISTORY_QOS, 1));

  // graspd may not be up yet: send only once it reads frames, answers on our reader and says it is ready.
  v1::ServiceStatus status;
  bool have_status = false;
  const auto ready = [&] {
    v1::ServiceStatus s;
    dds::SampleInfo info;
    while (statuses->take_next_sample(&s, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data) {
        status = s;
        have_status = true;
      }
    }
    return matched_readers(frames) > 0 && matched_writers(results) > 0 && have_status && status.ready();
  };
  switch (wait_until(deadline, ready)) {
    case WaitOutcome::kDone:
      break;
    case WaitOutcome::kInterrupted:
      return report_interrupted();
    case WaitOutcome::kTimedOut: {
      if (!have_status && matched_readers(frames) == 0) {
        const std::string service = o.service.empty() ? "" : " --service " + o.service;
        spdlog::error("no graspd on DDS domain {}{} within {} s (is graspd running with --domain {}{}?)", o.domain,
                      service.empty() ? "" : ", service " + o.service, o.timeout_s, o.domain, service);
      } else if (have_status && !status.ready()) {
        std::string workers;
        for (const auto& w : status.workers()) workers += fmt::format(" {}={}", w.name(), worker_state_name(w.state()));
        spdlog::error("graspd on DDS domain {} is not ready after {} s (workers:{})", o.domain, o.timeout_s, workers);
      } else {
        spdlog::error(
            "graspd on DDS domain {} half connected after {} s: frame writer matched {} reader(s), "
            "result reader {} writer(s), service status {}",
            o.domain, o.timeout_s, matched_readers(frames), matched_writers(results),
            have_status ? "seen" : "not seen");
      }
      return kExitTimeout;
    }
  }

  // graspd's reader drops a frame written before it accepted a heartbeat of our writer (see
  // enable_heartbeat_on_demand): heartbeat for a while first.
  const auto heartbeat = [&] {
    send_heartbeat(frames);
    return false;
  };
  if (wait_until(Clock::now() + kHeartbeatSettle, heartbeat, kHeartbeatInterval) == WaitOutcome::kInterrupted) {
    return report_interrupted();
  }
  v1::DepthFrame frame = make_frame(files->camera, std::move(files->depth), request_id);
  spdlog::info("sending request {} ({}x{} {}) to graspd {} on domain {}", request_id, frame.width(), frame.height(),
               frame.encoding(), status.version(), o.domain);
  if (!frames->write(&frame)) {
    spdlog::error("cannot write the frame");
    return kExitFailed;
  }

  v1::GraspResult result;
  bool answered = false;
  const auto answer = [&] {
    v1::GraspResult r;
    dds::SampleInfo info;
    while (!answered && results->take_next_sample(&r, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data && r.request_id() == request_id) {
        result = std::move(r);
        answered = true;
      }
    }
    return answered;
  };
  switch (wait_until(deadline, answer)) {
    case WaitOutcome::kDone:
      break;
    case WaitOutcome::kInterrupted:
      return report_interrupted();
    case WaitOutcome::kTimedOut:
      spdlog::error("no result for request {} within {} s", request_id, o.timeout_s);
      return kExitTimeout;
  }

  std::cout << result_json(result).dump() << std::endl;
  if (result.status() != v1::STATUS_OK) {
    spdlog::error("request {} failed ({}): {}", request_id, status_name(result.status()), result.message());
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace graspd::fastdds
