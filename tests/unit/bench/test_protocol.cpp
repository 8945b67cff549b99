// The tabletop protocol in-process on identical scenes: the analytic proposer grasps, the random
// floor does not (issue "what must hold": GSR >= 40 % vs < 15 %).
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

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

/// One scene of one object whose every grasp overruns the trial's budget.
class OverrunBackend final : public Backend {
 public:
  Scene load_scene(int) override { return {"tabletop", {{2, "box"}}}; }
  Observation observe() override {
    Observation o;
    o.depth = cv::Mat1f(4, 4, 0.5f);
    o.mask = cv::Mat1w(4, 4, static_cast<uint16_t>(2));
    o.grasps.resize(1);
    o.chosen = 0;
    o.proposals = 1;
    return o;
  }
  Execution execute(const GraspProposal&) override {
    return {"trial overrun", -1, 0.25, "simulation budget exceeded in the lift"};
  }
  int visible_objects() override { return 1; }
};

TEST(ProtocolReport, TrialOverrunsAreCountedApart) {
  ProtocolConfig p;
  p.scenes = 1;
  OverrunBackend backend;
  const ProtocolReport r = run_protocol(backend, p);
  EXPECT_EQ(r.attempts, 2);  // the tabletop limit: two consecutive failures
  EXPECT_EQ(r.successes, 0);
  const auto j = r.to_json();
  EXPECT_EQ(j["trial_overruns"], 2);
  EXPECT_EQ(j["outcomes"]["trial overrun"], 2);
  EXPECT_FALSE(j["outcomes"].contains("failed to grasp"));
  const std::string dir = ::testing::TempDir() + "/overrun_report_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  write_markdown_report(r, dir, {});
  std::ifstream md(dir + "/report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Trial overruns"), std::string::npos) << text;
  EXPECT_NE(text.find("| trial overrun | 2 |"), std::string::npos) << text;
  EXPECT_NE(text.find("simulation budget exceeded in the lift"), std::string::npos) << text;  // slowest trials
  std::filesystem::remove_all(dir);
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

/// A closed box as OBJ text (size in metres).
std::string box_obj(double x, double y, double z) {
  std::string obj;
  for (int i = 0; i < 8; ++i) {
    obj += "v " + std::to_string((i & 1 ? 0.5 : -0.5) * x) + " " + std::to_string((i & 2 ? 0.5 : -0.5) * y) + " " +
           std::to_string((i & 4 ? 0.5 : -0.5) * z) + "\n";
  }
  // Outward, counter-clockwise faces of the cube with vertex i = (x bit 0, y bit 1, z bit 2).
  obj += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  return obj;
}

TEST(DomesticProtocol, ObjectsComeFromTheObjectSetAndEveryFurnitureTypeIsCounted) {
  const auto dir = std::filesystem::temp_directory_path() / ("graspd-object-set-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "tea_box.obj") << box_obj(0.05, 0.07, 0.12);
  std::ofstream(dir / "flat_box.obj") << box_obj(0.06, 0.10, 0.04);
  ProtocolConfig p;
  p.protocol = "domestic";
  p.scenes = 3;
  p.seed = 2;
  p.max_consecutive_failures = 2;
  p.object_set = dir.string();
  Config config;
  config.inference.analytic.smoothing_px = 5;
  const ProtocolReport r = run_in_process(p, config);
  std::filesystem::remove_all(dir);
  EXPECT_GT(r.attempts, 0);
  for (const auto& [shape, counts] : r.per_shape) EXPECT_TRUE(shape == "tea_box" || shape == "flat_box") << shape;
  Tally sum;
  for (const auto& [kind, t] : r.per_furniture) {
    EXPECT_NE(kind, "tabletop");
    sum.attempts += t.attempts;
    sum.objects += t.objects;
    sum.successes += t.successes;
  }
  EXPECT_EQ(sum.attempts, r.attempts);
  EXPECT_EQ(sum.objects, r.objects);
  EXPECT_EQ(sum.successes, r.successes);
  EXPECT_EQ(r.to_json().at("max_consecutive_failures").get<int>(), 2);
}

}  // namespace
}  // namespace graspd::bench
