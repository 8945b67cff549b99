#pragma once
/// @file
/// A soak (docs/reliability.md): run_load at the rate graspd sustains for a long time while each
/// process's resident memory and open file descriptors are sampled once a second; a CSV and a PNG
/// plot of them and of the latency, and the growth after warm-up.

#include <map>
#include <string>
#include <vector>

#include "graspd/bench/load.hpp"

namespace graspd::bench {

/// What /proc says of a process now (NaN / -1 when it is gone).
struct ProcessUsage {
  double rss_mb = 0;
  int fds = -1;
};
ProcessUsage process_usage(int pid);

struct SoakOptions {
  LoadOptions load;          ///< closed_loop is what "the sustainable rate" means
  double warmup_s = 60;      ///< growth is measured from the end of the warm-up
  int daemon_pid = 0;        ///< graspd's own process (0: only the workers, from the status)
  std::string csv, png;      ///< where the samples and the plot go (empty: not written)
};

struct SoakProcess {
  std::string name;
  /// The floor (smallest sample) of the first and the last window after the warm-up, and its growth.
  double rss_start_mb = 0, rss_end_mb = 0, growth_pct = 0;
  int fds_start = 0, fds_end = 0;
  uint32_t restarts = 0;
};

struct SoakReport {
  LoadReport load;
  std::vector<SoakProcess> processes;
  double window_s = 0;    ///< length of the windows compared
  uint64_t errors = 0;    ///< answers other than ok and skipped, and lost ones
  nlohmann::json to_json() const;
};

SoakReport run_soak(const SoakOptions& options);

}  // namespace graspd::bench
