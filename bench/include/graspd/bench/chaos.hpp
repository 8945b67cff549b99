#pragma once
/// @file
/// Chaos under load (docs/reliability.md): while run_load's clients stream frames at a live
/// graspd on this host, its workers are killed (SIGKILL), stopped (SIGTERM) and hung (SIGSTOP,
/// SIGCONT a while later) at random, one fault at a time. Every request must still get exactly one
/// answer, and the service must be ready again after every fault.

#include <cstdint>
#include <string>
#include <vector>

#include "graspd/bench/load.hpp"

namespace graspd::bench {

struct ChaosOptions {
  LoadOptions load;
  uint64_t seed = 1;
  /// After the service is ready again, the next fault comes after a gap uniform in [min, max] s.
  double gap_min_s = 1.0, gap_max_s = 4.0;
  /// A hang lasts uniform in [min, max] s: longer than service.heartbeat_timeout_s, graspd kills
  /// and replaces the worker; shorter, the worker goes on where it stopped.
  double hang_min_s = 0.5, hang_max_s = 6.0;
  std::vector<std::string> workers{"perception", "inference", "planner"};
  std::vector<std::string> kinds{"kill", "term", "hang"};
};

struct ChaosFault {
  double at_s = 0;       ///< since the chaos started
  std::string worker, kind;
  int pid = 0;
  double hang_s = 0;     ///< kind "hang": how long it was stopped
  bool replaced = false; ///< graspd started a new process for the worker
  /// From the fault (kill, term) or the end of a hang to the first status that is ready with the
  /// worker running again (NaN: never, within the run).
  double ready_after_s = 0;
  /// From the first status showing the new process to the first ready status (replaced only).
  double restart_to_ready_s = 0;
};

struct ChaosReport {
  LoadReport load;
  std::vector<ChaosFault> faults;
  /// Every fault was followed by a ready service.
  bool recovered() const;
  nlohmann::json to_json() const;
};

/// Runs the load with faults; graspd must run on this host (its workers get the signals).
ChaosReport run_chaos(const ChaosOptions& options);

}  // namespace graspd::bench
