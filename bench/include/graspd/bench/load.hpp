#pragma once
/// @file
/// Load on a live graspd over DDS: several clients, each its own participant and camera stream,
/// send frames at a fixed rate while one more client watches every answer published. What was
/// sent and what came back: by status, lost (never answered), duplicated (answered twice) and
/// foreign (an answer to no request sent), latency of the served frames, and a per-second
/// timeline. The overload and chaos benchmarks and tests are built on it.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "graspd/client/client.hpp"

namespace graspd::bench {

struct LoadOptions {
  uint32_t domain = 0;
  std::string service;     ///< graspd's service name ("" = the unnamed one)
  std::string config_xml;  ///< Cyclone XML of the clients; empty = graspd's built-in one
  int clients = 3;
  double fps = 30;                                ///< per client
  std::chrono::duration<double> duration{10.0};   ///< of sending
  /// After the last frame, how long to wait for the answers still missing (then they are lost).
  std::chrono::duration<double> drain{20.0};
  bool stream_ids = true;  ///< each client's frames are one stream ("client-<i>"); false: none
  /// Each client sends its next frame only once its last one is answered (and at most `fps`):
  /// the rate graspd sustains for it, instead of a fixed one.
  bool closed_loop = false;
  std::vector<formats::DepthRequest> frames;  ///< each client cycles through them (at an offset)
};

struct LoadSecond {
  uint64_t sent = 0, ok = 0, skipped = 0, refused = 0, other = 0;  ///< refused: "unavailable"
  std::vector<double> ok_latency_ms;  ///< of the served frames sent in this second
};

struct LoadReport {
  uint64_t sent = 0, answered = 0, lost = 0, duplicated = 0, foreign = 0;
  /// Frames a client could not publish (Client::send threw): not sent, so not in `sent`.
  uint64_t send_failed = 0;
  /// The first few of those per client ("not sent: <why>"), and what ended a client or the
  /// watching client early.
  std::vector<std::string> errors;
  std::map<std::string, uint64_t> by_status;
  std::vector<double> ok_latency_ms;  ///< sent to answered, served frames
  std::vector<LoadSecond> seconds;    ///< by the second the frame was sent
  double duration_s = 0;              ///< of sending, as measured
  /// The first few answers that were not "ok", as "status: message" (what a user sees).
  std::vector<std::string> examples;

  /// Frames not sent, lost, answered twice, and answers to no request: 0 in a clean run.
  uint64_t failures() const { return send_failed + lost + duplicated + foreign; }
  uint64_t count(const std::string& status) const {
    auto it = by_status.find(status);
    return it == by_status.end() ? 0 : it->second;
  }
  nlohmann::json to_json() const;
};

/// "<CPU model>, <n> cores": the machine a benchmark ran on.
std::string machine_description();

/// Writes a benchmark's JSON report to `path` (nothing when empty); 1, with a message on stderr,
/// when it cannot, else 0.
int write_json_report(const nlohmann::json& report, const std::string& path);

/// `count` frames of a protocol's scenes as the mock robot renders them (its camera, seen from the
/// protocol's viewpoints, with the sensor noise when `noise`): what the load sends.
std::vector<formats::DepthRequest> scene_frames(const std::string& protocol, uint64_t seed, int count,
                                               bool noise = true);

/// Runs the load. `tick` (may be empty) is called on the calling thread about every 20 ms while
/// frames are sent, with the seconds since the start, and may block briefly (fault injection);
/// `stop` (may be empty) ends the sending early. Throws std::runtime_error when graspd is not
/// ready within 30 s, and rethrows what `tick` throws (after stopping the clients). A client's own
/// failures never throw: they are in the report's send_failed and errors.
LoadReport run_load(const LoadOptions& options, const std::function<void(double)>& tick = {},
                    const std::atomic<bool>* stop = nullptr);

}  // namespace graspd::bench
