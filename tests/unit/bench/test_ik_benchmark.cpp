#include <gtest/gtest.h>

#include "graspd/bench/ik_benchmark.hpp"
#include "graspd/kinematics/robot.hpp"

namespace graspd::bench {
namespace {

TEST(IkBenchmark, ReportsTheShippedRobotsSuccessRateAndTimes) {
  IkBenchmarkOptions o;
  o.robot = kinematics::default_robot_path();
  o.poses = 100;
  o.time_budget_s = 0.05;  // the benchmark's own 5 ms is for an idle machine; the test counts, not times
  const nlohmann::json r = run_ik_benchmark(o);
  EXPECT_EQ(r["dof"], 8);
  EXPECT_EQ(r["poses"], 100);
  EXPECT_EQ(r["solved"].get<int>() + r["no_solution"].get<int>() + r["out_of_reach"].get<int>(), 100);
  EXPECT_GE(r["solved"].get<int>(), 98);
  EXPECT_EQ(r["out_of_reach"], 0);  // every pose is the TCP at some joint positions
  EXPECT_GT(r["time_ms"]["p99"].get<double>(), 0.0);
  EXPECT_LE(r["time_ms"]["p50"].get<double>(), r["time_ms"]["p99"].get<double>());

  o.base_link = "torso_lift_link";  // the arm alone
  EXPECT_EQ(run_ik_benchmark(o)["dof"], 7);
  o.base_link = "no_such_link";
  EXPECT_THROW(run_ik_benchmark(o), std::runtime_error);
}

}  // namespace
}  // namespace graspd::bench
