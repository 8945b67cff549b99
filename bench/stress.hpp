#pragma once
// graspd-bench's reliability and scale-out commands (docs/reliability.md, docs/deploy.md):
// overload, chaos, soak, pool.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace graspd::bench_cli {

struct StressOptions {
  uint32_t domain = 0;
  std::string service;         ///< graspd's service name ("" = the unnamed one)
  bool spawn = false;          ///< start graspd beside this binary for the run
  std::string config_file;     ///< graspd's configuration (with --spawn)
  std::string protocol = "tabletop";
  uint64_t seed = 1;
  int clients = 3;
  double seconds = 60;         ///< overload: per rate; chaos: of load
  double minutes = 60;         ///< soak
  double fps = 0;              ///< soak: per client cap (0: none, closed loop)
  double warmup_s = 60;        ///< soak
  double calibrate_s = 20;     ///< overload: measuring the sustainable rate
  int inference_workers = 0;   ///< with --spawn: graspd --inference-workers (0: its config's)
  std::vector<int> pool_sizes{1, 2, 3};  ///< pool: the inference workers of each run
  std::string json_out, out_dir;
};

/// Adds the three subcommands; returns them so that main can tell which one was chosen.
struct StressCommands {
  CLI::App* overload = nullptr;
  CLI::App* chaos = nullptr;
  CLI::App* soak = nullptr;
  CLI::App* pool = nullptr;
};
StressCommands add_stress_commands(CLI::App& app, StressOptions& options);

int run_overload(const StressOptions& options);
int run_chaos(const StressOptions& options);
int run_soak(const StressOptions& options);
int run_pool(const StressOptions& options);

}  // namespace graspd::bench_cli
