#pragma once
/// @file
/// The IK benchmark as TRAC-IK's authors run theirs: random reachable poses (the TCP at joint
/// positions drawn uniformly within the limits), each solved from the same seed within a time
/// budget; the success rate and the time per solve.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace graspd::bench {

struct IkBenchmarkOptions {
  std::string robot;      ///< robot description YAML (models/robots/)
  std::string base_link;  ///< another base for the chain ("" = the planning group's)
  int poses = 10000;
  double time_budget_s = 0.005;
  double tolerance = 1e-5;  ///< m and rad
  uint64_t seed = 1;
};

/// Runs it and returns the report (keys: poses, solved, success_rate, out_of_reach, no_solution,
/// time_ms {mean, p50, p99, max}, attempts_mean, robot, chain, dof); throws on a bad description.
nlohmann::json run_ik_benchmark(const IkBenchmarkOptions& options);

}  // namespace graspd::bench
