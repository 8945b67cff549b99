#pragma once
/// @file
/// The arm's motion planning on benchmark scenes: for every scene one noisy frame from
/// the protocol's camera, the robot standing where a mobile robot would (sim::robot_base_pose), the
/// service's pipeline with planner.arm on; per planned grasp its status and planning time, per
/// frame the planner stage's time and the whole pipeline's.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspd/config/config.hpp"

namespace graspd::bench {

struct ArmBenchmarkOptions {
  std::string protocol = "tabletop";  ///< "tabletop" or "domestic"
  int scenes = 30;
  int objects = 1;        ///< tabletop: per scene
  uint64_t seed = 1;
  bool noise = true;
  double base_radius = 0.27;  ///< m, the robot's base (the shipped robot's) kept clear of the furniture
  /// OMPL's planners compared (planner::compare_planners) on every query to a pre-grasp posture
  /// that the straight motion could not take; empty: none.
  std::vector<std::string> compare_planners;
  int compare_runs = 10;
  double compare_time_s = 0.25;  ///< per run
  std::string ompl_log;          ///< OMPL's benchmark log of the last query compared, when set
};

/// Runs it with `config` (planner.arm switched on) and returns the report (keys: protocol, scenes,
/// frames, planned, reachable, reachable_share, statuses, planning_ms, planning_ms_reachable,
/// planner_stage_ms, arm_world_ms, pipeline_ms (each {p50, p99, max, mean}), per_kind, config;
/// with compare_planners, "planners": per planner queries, runs, solved, time_ms).
nlohmann::json run_arm_benchmark(const ArmBenchmarkOptions& options, Config config);

}  // namespace graspd::bench
