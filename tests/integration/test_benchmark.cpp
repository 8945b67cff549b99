// The benchmark protocols through the live service: graspd-bench drives graspd and
// graspd-mockrobot --serve over DDS, and the mock robot answers bad requests with errors.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "command_line.hpp"
#include "daemon_fixture.hpp"
#include "graspd/common/endpoints.hpp"
#include "graspd/sim/episode.hpp"

namespace graspd::integration {
namespace {

int run_quietly(const std::string& command) {
  const int status = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / (name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

const std::string kBenchmarkConfig = std::string(GRASPD_SOURCE_DIR) + "/deploy/benchmark.yaml";

TEST(ServiceBenchmark, TabletopFiveObjectsThroughTheServiceReportsEveryMetric) {
  const std::string dir = temp_dir("graspd-bench-tabletop");
  const int rc = run_quietly(bin_dir() + "/graspd-bench run --protocol tabletop --objects 5 --scenes 2 --seed 1 --spawn " +
                             "--domain 113 --config " + kBenchmarkConfig + " --json " + dir + "/out.json --report " + dir);
  ASSERT_EQ(rc, 0);
  const auto j = read_json(dir + "/out.json");
  EXPECT_EQ(j.at("backend"), "service");
  EXPECT_EQ(j.at("objects").get<int>(), 10);
  const int attempts = j.at("attempts").get<int>();
  EXPECT_GE(attempts, 2) << "two scenes, at least one attempt each";
  int counted = 0;
  for (const auto& [outcome, n] : j.at("outcomes").items()) counted += n.get<int>();
  EXPECT_EQ(counted, attempts) << "every attempt has exactly one outcome";
  for (const char* key : {"gsr", "cr", "vcr", "fitness"}) {
    const double v = j.at(key).get<double>();
    EXPECT_GE(v, 0.0) << key;
    EXPECT_LE(v, 1.0) << key;
  }
  EXPECT_GT(j.at("gsr").get<double>(), 0.0) << "the default proposer (GP-net+) lifts something in ten objects";
  EXPECT_GT(j.at("latency").at("proposer").at("p50_ms").get<double>(), 0.0) << "stage timings came from the service";
  EXPECT_TRUE(std::filesystem::exists(dir + "/report.md"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/outcomes.png"));
}

// Several proposers in one run: each on the same scenes, the JSON keyed by proposer, a table of
// them side by side at the end.
// The robot's arm through the service: graspd plans it (--spawn switches planner.arm.enabled on,
// and perception.map kept for the head's views), graspd-mockrobot --serve renders the robot's head
// camera, looks around where it comes to stand, and its Simbody arm follows the plan graspd-bench
// sends with the grasp.
TEST(ServiceBenchmark, TheArmExecutesThePlansGraspdSends) {
  const std::string dir = temp_dir("graspd-bench-arm");
  std::ofstream(dir + "/arm.yaml") << "planner:\n  arm:\n    time_budget_s: 5\n    grasp_time_budget_s: 2\n";
  const int rc = run_quietly(bin_dir() + "/graspd-bench run --protocol tabletop --objects 1 --scenes 3 --seed 1 " +
                             "--executor arm --spawn --domain 164 --config " + dir + "/arm.yaml --json " + dir +
                             "/out.json");
  ASSERT_EQ(rc, 0);
  const auto j = read_json(dir + "/out.json");
  EXPECT_EQ(j.at("backend"), "service");
  EXPECT_EQ(j.at("executor"), "arm");
  EXPECT_GT(j.at("arm").at("planned").get<int>(), 0);
  EXPECT_GT(j.at("arm").at("reachable").get<int>(), 0);
  EXPECT_GE(j.at("arm").at("views_sent").get<int>(), 3) << "the head looked around first (--views 3)";
  EXPECT_EQ(j.at("arm").at("views_per_stance").get<int>(), 3);
  EXPECT_GT(j.at("successes").get<int>(), 0) << j.dump();
  const std::set<std::string> known{"success",      "approach collides", "failed to grasp", "grasped furniture",
                                    "retreat collides", "trial overrun", "unreachable",     "arm collides",
                                    "no plan",      "no proposal"};
  for (const auto& [outcome, n] : j.at("outcomes").items()) EXPECT_TRUE(known.count(outcome)) << outcome;
}

TEST(InProcessBenchmark, SeveralProposersRunOnTheSameScenesAndAreComparedAtTheEnd) {
  const std::string dir = temp_dir("graspd-bench-compare");
  const auto run = run_command(bin_dir() + "/graspd-bench run --in-process --protocol tabletop --objects 1 --scenes 2 " +
                               "--seed 3 --proposer gpnet,random --json " + dir + "/out.json --report " + dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = read_json(dir + "/out.json");
  ASSERT_TRUE(j.contains("gpnet") && j.contains("random")) << j.dump();
  EXPECT_EQ(j.at("gpnet").at("proposer"), "gpnet");
  EXPECT_EQ(j.at("random").at("proposer"), "random");
  EXPECT_EQ(j.at("gpnet").at("objects"), j.at("random").at("objects")) << "the same scenes";
  EXPECT_TRUE(std::filesystem::exists(dir + "/gpnet/report.md"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/random/report.md"));
  const auto table = run.out.find("same scenes (seed 3)");
  ASSERT_NE(table, std::string::npos) << run.out;
  EXPECT_NE(run.out.find("gpnet", table), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("random", table), std::string::npos) << run.out;

  // A proposer named twice is a usage error that says so, before any scene runs.
  const auto twice = run_command(bin_dir() + "/graspd-bench run --in-process --protocol tabletop --scenes 1 " +
                                 "--proposer random,analytic,random");
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("'random' twice"), std::string::npos) << twice.err;
}

/// A seed whose first two domestic scenes are a table (rectangular or round) and a shelf.
uint64_t seed_with_table_and_shelf() {
  sim::EpisodeConfig config;
  config.protocol = sim::Protocol::Domestic;
  for (uint64_t seed = 1; seed < 200; ++seed) {
    std::set<std::string> kinds;
    for (int k = 0; k < 2; ++k) {
      const std::string kind = sim::Episode(config, seed, k).kind();
      kinds.insert(kind == "round_table" ? "table" : kind);
    }
    if (kinds == std::set<std::string>{"table", "shelf"}) return seed;
  }
  return 0;
}

TEST(ServiceBenchmark, DomesticThroughTheServiceReportsTablesAndShelvesSeparately) {
  const uint64_t seed = seed_with_table_and_shelf();
  ASSERT_NE(seed, 0u);
  const std::string dir = temp_dir("graspd-bench-domestic");
  const int rc = run_quietly(bin_dir() + "/graspd-bench run --protocol domestic --scenes 2 --max-failures 2 --seed " +
                             std::to_string(seed) + " --spawn --domain 114 --config " + kBenchmarkConfig + " --json " +
                             dir + "/out.json");
  ASSERT_EQ(rc, 0);
  const auto j = read_json(dir + "/out.json");
  const auto& per = j.at("per_furniture");
  ASSERT_EQ(per.size(), 2u) << per.dump();
  int attempts = 0, objects = 0;
  bool table = false, shelf = false;
  for (const auto& [kind, t] : per.items()) {
    table |= kind == "table" || kind == "round_table";
    shelf |= kind == "shelf";
    attempts += t.at("attempts").get<int>();
    objects += t.at("objects").get<int>();
    EXPECT_GE(t.at("attempts").get<int>(), 1) << kind;
    for (const char* key : {"gsr", "cr", "vcr", "fitness"}) EXPECT_TRUE(t.contains(key)) << kind << " " << key;
  }
  EXPECT_TRUE(table && shelf) << per.dump();
  EXPECT_EQ(attempts, j.at("attempts").get<int>());
  EXPECT_EQ(objects, j.at("objects").get<int>());
}

class MockWorld : public DaemonTest {};

TEST_F(MockWorld, BadRequestsAreAnsweredWithErrorsAndTheWorldKeepsServing) {
  start(115);
  service::ChildProcess robot(bin_dir() + "/graspd-mockrobot", {"--domain", "115", "--serve"});
  dds::Participant p(115);
  dds::Writer<graspd_v1_sim_SceneCommand> commands(p, endpoints::scene_command());
  dds::Reader<graspd_v1_sim_SceneState> states(p, endpoints::scene_state());
  dds::Writer<graspd_v1_sim_ExecuteGrasp> executes(p, endpoints::execute_grasp());
  dds::Reader<graspd_v1_sim_ExecutionResult> results(p, endpoints::execution_result());
  eventually([&] { return commands.matched() && states.matched() && executes.matched() && results.matched(); });
  ASSERT_TRUE(commands.matched() && results.matched()) << "graspd-mockrobot --serve did not come up";

  struct Reply {
    bool ok = false;
    std::string message, kind;
    size_t objects = 0, mask = 0;
  };
  const auto send = [&](graspd_v1_sim_SceneCommand c) {
    commands.write(c);
    std::optional<Reply> got;
    eventually([&] {
      states.take_each([&](const graspd_v1_sim_SceneState& s) {
        if (s.command_id == c.command_id) got = Reply{s.ok, s.message, s.kind, s.objects._length, s.mask._length};
      });
      return got.has_value();
    });
    return got;
  };
  graspd_v1_sim_SceneCommand capture{};
  capture.command_id = 1;
  capture.kind = graspd_v1_sim_COMMAND_CAPTURE;
  capture.request_id = 7;
  auto r = send(capture);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->ok);
  EXPECT_NE(r->message.find("no scene loaded"), std::string::npos) << r->message;

  graspd_v1_sim_ExecuteGrasp grasp{};
  grasp.request_id = 7;
  grasp.pose_base.orientation.w = 1;
  grasp.width = 0.05;
  executes.write(grasp);
  std::optional<graspd_v1_sim_ExecutionOutcome> outcome;
  eventually([&] {
    results.take_each([&](const graspd_v1_sim_ExecutionResult& e) {
      if (e.request_id == 7) outcome = e.outcome;
    });
    return outcome.has_value();
  });
  ASSERT_TRUE(outcome);
  EXPECT_EQ(*outcome, graspd_v1_sim_OUTCOME_ERROR);

  graspd_v1_sim_SceneCommand load{};
  load.command_id = 2;
  load.kind = graspd_v1_sim_COMMAND_LOAD_SCENE;
  load.protocol = graspd_v1_sim_PROTOCOL_TABLETOP;
  load.objects = 0;  // out of range
  r = send(load);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->ok);
  EXPECT_NE(r->message.find("objects"), std::string::npos) << r->message;

  load.command_id = 3;
  load.objects = 2;
  load.seed = 5;
  r = send(load);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->ok) << r->message;
  EXPECT_EQ(r->kind, "tabletop");
  EXPECT_EQ(r->objects, 2u);
  capture.command_id = 4;
  capture.request_id = client().reserve_request_id();
  r = send(capture);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->ok) << r->message;
  EXPECT_EQ(r->mask, 640u * 480u);
  auto result = client().wait_result(capture.request_id, std::chrono::seconds(30));
  ASSERT_TRUE(result) << result.error();
  EXPECT_TRUE(result->ok) << "the mock robot's frame reached graspd under the client's request id";
  EXPECT_FALSE(robot.poll()) << "the mock robot is still serving";
}

}  // namespace
}  // namespace graspd::integration
