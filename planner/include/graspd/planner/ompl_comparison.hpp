#pragma once
/// @file
/// OMPL's planners compared on graspd's joint-space queries with OMPL's own benchmarking
/// (ompl::tools::Benchmark): how the arm planner's planner (planner.arm.planner) is chosen.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspd/planner/arm_collision.hpp"

namespace graspd::planner {

/// One planner's runs on one query.
struct PlannerRuns {
  std::string planner;
  int runs = 0, solved = 0;
  std::vector<double> times_s;  ///< of every run, solved or not (an unsolved run takes max_time_s)
};

/// Runs every planner `runs` times from start to goal in `world`, each run at most max_time_s,
/// without simplification (the time to plan, not to polish); with log_path, OMPL's log of the
/// experiment is written there (ompl_benchmark_statistics.py reads it).
std::vector<PlannerRuns> compare_planners(const ArmCollisionWorld& world, const Eigen::VectorXd& start,
                                          const Eigen::VectorXd& goal, const std::vector<std::string>& planners,
                                          int runs, double max_time_s, const std::string& log_path = "");

}  // namespace graspd::planner
