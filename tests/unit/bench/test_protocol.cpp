// The tabletop protocol in-process on identical scenes: the analytic proposer grasps, the random
// floor does not (issue "what must hold": GSR >= 40 % vs < 15 %).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "graspd/bench/protocol.hpp"

namespace graspd::bench {
namespace {

ProtocolReport run(const std::string& proposer) {
  ProtocolConfig p;
  p.objects = 1;
  p.scenes = 10;
  p.seed = 1;
  p.proposer = proposer;
  Config config;
  config.inference.analytic.smoothing_px = 5;  // the thesis's sensor noise is on
  return run_in_process(p, config);
}

TEST(TabletopProtocol, AnalyticGraspsAndTheRandomFloorDoesNotOnTheSameScenes) {
  const ProtocolReport analytic = run("analytic");
  const ProtocolReport random = run("random");
  EXPECT_EQ(analytic.objects, 10);
  EXPECT_EQ(random.objects, analytic.objects);
  EXPECT_GE(analytic.gsr(), 0.40) << analytic.to_json().dump();
  EXPECT_LT(random.gsr(), 0.15) << random.to_json().dump();
  EXPECT_GT(analytic.cr(), random.cr());
  const auto j = analytic.to_json();
  for (const char* key : {"gsr", "cr", "vcr", "fitness", "attempts", "outcomes"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.at("attempts").get<int>(), analytic.attempts);
}

}  // namespace
}  // namespace graspd::bench
