#pragma once
/// @file
/// The daemon's status, without DDS: what it says of the service and its workers (the daemon
/// writes it as ServiceStatus, DeliveryStatus and WorkerPlaces), and when it is said.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "graspd/service/supervisor.hpp"

namespace graspd::service {

/// What the daemon counts of its answers and of its writes.
struct ServiceCounters {
  uint64_t received = 0, answered_ok = 0, answered_error = 0;
  uint64_t write_errors = 0, results_undelivered = 0;  ///< failed DDS writes; answers among them
  std::string last_write_error;
  /// Changes whenever anything a client watches changed.
  uint64_t total() const { return received + answered_ok + answered_error + write_errors; }
};

/// One worker as the status reports it, and where it runs.
struct WorkerReport {
  std::string name;
  WorkerState state = WorkerState::Stopped;
  int32_t pid = 0;
  uint32_t restarts = 0;
  uint64_t frames_served = 0, errors = 0;
  double latency_p50_ms = 0, latency_p99_ms = 0;
  bool local = true;
  std::string host;
  uint32_t in_flight = 0;        ///< inference: requests assigned to it and not yet answered
  bool lost = false;             ///< remote: its heartbeats stopped
  double heartbeat_age_s = -1;   ///< -1 before its first heartbeat
};

/// The report of the workers the supervisor holds at `now`; `assigned_to` counts the requests an
/// inference worker (by its instance) holds.
std::vector<WorkerReport> report_workers(const Supervisor& supervisor,
                                         const std::function<size_t(uint64_t instance)>& assigned_to,
                                         std::chrono::steady_clock::time_point now);

/// When the status goes out: every `period`, and soon after a counter changed, but not more often
/// than every kMinInterval; at once after reset() (readiness changed).
class StatusSchedule {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::milliseconds kMinInterval{100};

  explicit StatusSchedule(double period_s) : period_(period_s) {}
  bool due(Clock::time_point now, uint64_t counted) const {
    const auto since = now - last_;
    return since > period_ || (counted != counted_ && since > kMinInterval);
  }
  void published(Clock::time_point now, uint64_t counted) {
    last_ = now;
    counted_ = counted;
  }
  void reset() { last_ = {}; }

 private:
  std::chrono::duration<double> period_;
  Clock::time_point last_{};
  uint64_t counted_ = 0;
};

}  // namespace graspd::service
