#include <gtest/gtest.h>

#include "graspd/bench/arm_benchmark.hpp"

namespace graspd::bench {
namespace {

TEST(ArmBenchmark, PlansTheBestGraspsOfTabletopScenesAndCountsEveryOutcome) {
  ArmBenchmarkOptions o;
  o.scenes = 4;
  Config config;  // the analytic proposer needs no model file
  config.inference.proposer = "analytic";
  config.planner.arm.time_budget_s = 5;  // the test counts, it does not time
  config.planner.arm.grasp_time_budget_s = 2;
  const nlohmann::json r = run_arm_benchmark(o, config);
  EXPECT_EQ(r["frames"], 4);
  EXPECT_EQ(r["top_k"], 5);
  int outcomes = 0;
  for (const auto& [status, n] : r["statuses"].items()) outcomes += n.get<int>();
  EXPECT_EQ(outcomes, r["planned"].get<int>());
  EXPECT_EQ(r["planning_ms"]["count"], r["planned"]);
  EXPECT_GT(r["planned"].get<int>(), 0);
  EXPECT_GT(r["reachable"].get<int>(), 0) << r.dump(1) << ": a robot at the table reaches some grasp on it";
  EXPECT_EQ(r["statuses"].value("planned", 0), r["reachable"].get<int>());
  EXPECT_EQ(r["per_kind"]["tabletop"]["frames"], 4);
}

}  // namespace
}  // namespace graspd::bench
