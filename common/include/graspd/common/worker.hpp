#pragma once
/// @file
/// What the three workers share on the wire: heartbeats to the daemon, "I hold this request"
/// events, and error results for requests they cannot finish.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "graspd/common/dds.hpp"
#include "graspd/common/latency.hpp"
#include "graspd/common/stages.hpp"

namespace graspd {

/// A worker's link to the daemon. accepted(), fail(), finish() and record() belong to the
/// worker's loop; heartbeats go out from a thread of their own, so a long frame never looks like
/// a dead process (a stuck frame is caught by the daemon's request timeout instead).
class WorkerLink {
 public:
  /// Heartbeats go out every `heartbeat_period_s` (service.heartbeat_period_s).
  WorkerLink(dds::Participant& participant, Worker worker, double heartbeat_period_s);
  ~WorkerLink();

  /// Tells the daemon this worker now holds `request_id`.
  void accepted(uint64_t request_id);
  /// Answers a request with an error (the daemon forwards it as the request's one result).
  void fail(uint64_t request_id, const graspd_v1_FrameHeader& header, graspd_v2_ResultStatus status,
            const std::string& message);
  /// Publishes a final result (the planner's ok answer).
  void finish(const graspd_v3_GraspResult& result);
  /// Counts one request this worker finished (ok or not) and its time in this worker.
  void record(double ms, bool ok);
  /// Serves request `request_id` with `serve`: an exception is answered as the request's internal
  /// error ("<worker> failed: ...") and counted, never thrown across a DDS callback, never silent.
  /// False when it was answered so: what the worker held of that request is then its to drop.
  template <class Serve>
  bool guarded(uint64_t request_id, const graspd_v1_FrameHeader& header, Serve&& serve) {
    try {
      serve();
      return true;
    } catch (const std::exception& e) {
      fail(request_id, header, graspd_v2_STATUS_INTERNAL_ERROR, std::string(name()) + " failed: " + e.what());
      record(0, false);
      return false;
    }
  }
  /// Starts publishing heartbeats every service.heartbeat_period_s until destruction;
  /// `connected` says whether the worker's downstream readers are matched.
  /// An inference worker's heartbeats name its proposer and that proposer's model.
  void start_heartbeats(std::function<bool()> connected, std::string proposer = "", std::string model = "");
  /// Stops the heartbeat thread (call before the endpoints `connected` looks at go away).
  void stop_heartbeats();

  const char* name() const { return to_string(worker_); }
  /// This process's instance (Heartbeat.instance): random, never 0.
  uint64_t instance() const { return instance_; }

 private:
  void publish_heartbeat(bool connected, const std::string& proposer, const std::string& model);

  Worker worker_;
  const std::string host_;     // this machine's name, sent in every heartbeat
  const uint64_t instance_;    // drawn at random when the link is made
  std::chrono::duration<double> period_;
  std::mutex mutex_;  // guards the counters below
  uint64_t served_ = 0, errors_ = 0;
  LatencyWindow latency_;
  std::atomic<bool> stop_{false};
  std::thread heartbeat_thread_;
  dds::Writer<graspd_v1_StageEvent> events_;
  dds::Writer<graspd_v3_GraspResult> results_;
  dds::Writer<graspd_v1_Heartbeat> heartbeats_;
};

/// Wall-clock now as a wire time stamp.
graspd_v1_Time now_stamp();

/// Owns the copies of strings a wire header points into.
struct HeaderCopy {
  graspd_v1_Time stamp{};
  std::string frame_id;
  explicit HeaderCopy(const graspd_v1_FrameHeader& h) : stamp(h.stamp), frame_id(wire::to_string(h.frame_id)) {}
  graspd_v1_FrameHeader lend() const { return {stamp, wire::lend(frame_id)}; }
};

}  // namespace graspd
