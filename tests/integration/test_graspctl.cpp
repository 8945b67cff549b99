// graspctl as a user runs it: files in, JSON out, exit codes.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "command_line.hpp"
#include "daemon_fixture.hpp"
#include "graspd/formats/files.hpp"
#include "graspd/testing/scenes.hpp"

namespace graspd::integration {
namespace {

class Graspctl : public DaemonTest {};

TEST_F(Graspctl, RequestPrintsTheResultJsonAndWritesTheOverlay) {
  start(109);
  const std::string dir = scratch_dir().string();
  const auto req = testing::make_request(testing::named_scene("box"), {});
  const RequestFiles files = write_request_files(dir, req);
  const std::string overlay = dir + "/overlay.png";
  const CommandRun r = run_command(bin_dir() + "/graspctl request --domain 109 --depth " + files.depth + " --camera " +
                                   files.camera + " --json --overlay " + overlay);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("status"), "ok");
  ASSERT_FALSE(j.at("grasps").empty());
  const auto& g = j.at("grasps")[0];
  EXPECT_EQ(g.at("position").size(), 3u);
  EXPECT_EQ(g.at("orientation").size(), 4u);
  EXPECT_EQ(g.at("pixel").size(), 2u);
  EXPECT_GT(g.at("width").get<double>(), 0.0);
  EXPECT_TRUE(j.at("timing_ms").contains("service_total"));
  const cv::Mat img = cv::imread(overlay);
  EXPECT_EQ(img.cols, 640);
  EXPECT_EQ(img.rows, 480);

  // A frame the service rejects: non-zero exit.
  auto bad = req.camera;
  bad.k[0] = -1;
  std::ofstream(dir + "/bad_camera.json") << formats::camera_to_json(bad).dump();
  const CommandRun e = run_command(bin_dir() + "/graspctl request --domain 109 --depth " + files.depth + " --camera " +
                                   dir + "/bad_camera.json --json");
  EXPECT_NE(e.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(e.out).at("status"), "error");

  const CommandRun s = run_command(bin_dir() + "/graspctl status --domain 109 --json");
  ASSERT_EQ(s.exit_code, 0);
  EXPECT_TRUE(nlohmann::json::parse(s.out).at("ready").get<bool>());
}

class ClosedLoop : public DaemonTest {};

TEST_F(ClosedLoop, MockRobotSendsFramesExecutesTheGraspsAndClearsTheScene) {
  start(112);  // the defaults: the mock robot's frames are noisy, as a real sensor's
  const CommandRun r = run_command(bin_dir() + "/graspd-mockrobot --domain 112 --objects 1 --scenes 1 --seed 1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("attempt 1:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 of 1 objects cleared"), std::string::npos) << r.out;
  auto status = client().status(std::chrono::seconds(5), true);
  ASSERT_TRUE(status) << status.error();
  EXPECT_GE(status->results_ok, 1u);
}

// The mock robot with an arm: it stands at the table, sends its joint state and its head camera's
// frames, and its Simbody arm follows the trajectories graspd planned for it.
TEST_F(ClosedLoop, MockRobotsArmFollowsThePlannedTrajectoriesAndClearsTheScene) {
  const auto config = testing::scratch_dir() / "arm.yaml";
  std::ofstream(config) << "planner:\n  arm:\n    enabled: true\n    time_budget_s: 5\n    grasp_time_budget_s: 2\n";
  start(161, {"--config", config.string()});
  // Seed 2: on seed 1's scene the shipped model's reachable grasp takes the arm past a table edge
  // the one frame did not see (the test after this one looks first).
  const CommandRun r = run_command(bin_dir() + "/graspd-mockrobot --domain 161 --objects 1 --scenes 1 --seed 2 "
                                               "--executor arm --views 0 --config " + config.string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("grasps planned are reachable"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("looked around"), std::string::npos) << "--views 0: one frame per attempt";
  EXPECT_NE(r.out.find("1 of 1 objects cleared"), std::string::npos) << r.out;
}

// Looking before reaching: where the robot comes to stand, its head sends three views on stream
// "head" first, which graspd keeps (perception.map kept), then the attempt's frame on that stream.
TEST_F(ClosedLoop, MockRobotsHeadLooksAroundWhereItStandsAndGraspdKeepsWhatItSaw) {
  const auto config = testing::scratch_dir() / "arm_kept.yaml";
  std::ofstream(config) << "perception:\n  map: kept\n"
                        << "planner:\n  arm:\n    enabled: true\n    time_budget_s: 5\n    grasp_time_budget_s: 2\n";
  start(152, {"--config", config.string()});
  const CommandRun r = run_command(bin_dir() + "/graspd-mockrobot --domain 152 --objects 1 --scenes 1 --seed 1 "
                                               "--max-failures 1 --executor arm --config " + config.string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("looked around: 3 of 3 views sent"), std::string::npos) << r.out;
  const CommandRun maps = run_command(bin_dir() + "/graspctl map status --domain 152 --json");
  ASSERT_EQ(maps.exit_code, 0) << maps.out << maps.err;
  const auto j = nlohmann::json::parse(maps.out);
  ASSERT_TRUE(j.contains("maps")) << maps.out;
  bool head = false;
  for (const auto& m : j.at("maps")) {
    if (m.at("stream_id") == "head") head = m.at("frames").get<int>() >= 4;  // three views and the attempt's
  }
  EXPECT_TRUE(head) << "graspd kept the head's views and the attempt's frame: " << maps.out;
}

// Without arm plans from graspd the robot cannot move its arm, and says so.
TEST_F(ClosedLoop, MockRobotsArmNeedsGraspdToPlanIt) {
  start(162);
  const CommandRun off = run_command(bin_dir() + "/graspd-mockrobot --domain 162 --objects 1 --scenes 1 --seed 1 "
                                                 "--executor arm");
  EXPECT_NE(off.exit_code, 0);
  EXPECT_NE((off.out + off.err).find("planner.arm.enabled"), std::string::npos) << off.out << off.err;
}

// graspctl status exits 0 when graspd is ready, 1 when it answers but is not, and --wait waits
// for readiness: scripts start graspd and wait with it.
TEST_F(Graspctl, StatusExitCodeSaysWhetherGraspdIsReadyAndWaitWaitsForIt) {
  const std::string dir = scratch_dir().string();
  // A worker that dies stays down for a minute: graspd answers, but is not ready.
  std::ofstream(dir + "/slow_restart.yaml") << "service:\n  restart_backoff_initial_s: 60\n  restart_backoff_max_s: 60\n";
  launch(126, {"--config", dir + "/slow_restart.yaml"});
  const CommandRun waited = run_command(bin_dir() + "/graspctl status --domain 126 --wait 60 --json");
  ASSERT_EQ(waited.exit_code, 0) << waited.out << waited.err;
  EXPECT_TRUE(nlohmann::json::parse(waited.out).at("ready").get<bool>());

  const int planner = worker_pid("planner");
  ASSERT_GT(planner, 0);
  ASSERT_EQ(kill(planner, SIGKILL), 0);
  ASSERT_TRUE(eventually([&] {
    auto s = client().status(std::chrono::seconds(2), true);
    return s && !s->ready;
  }));
  const CommandRun not_ready = run_command(bin_dir() + "/graspctl status --domain 126");
  EXPECT_EQ(not_ready.exit_code, 1) << not_ready.out << not_ready.err;
  EXPECT_NE(not_ready.out.find("NOT READY"), std::string::npos) << not_ready.out;
  const CommandRun still = run_command(bin_dir() + "/graspctl status --domain 126 --wait 1 --json");
  EXPECT_EQ(still.exit_code, 1) << still.out << still.err;
  EXPECT_FALSE(nlohmann::json::parse(still.out).at("ready").get<bool>());
}

// With perception.map kept, `graspctl map` tells what each stream's map holds, saves one as an
// OctoMap file and clears one; a stream without a map is an error that says so.
TEST_F(Graspctl, MapStatusSaveAndClearAStreamsKeptMap) {
  const auto dir = scratch_dir();
  std::ofstream((dir / "kept.yaml").string()) << "perception:\n  map: kept\n";
  start(189, {"--config", (dir / "kept.yaml").string()});
  formats::DepthRequest req = testing::make_request(testing::named_scene("box"), {});
  req.stream_id = "head";
  for (int i = 0; i < 2; ++i) {
    auto r = client().request(req, std::chrono::seconds(30));
    ASSERT_TRUE(r && r->ok);
  }
  const std::string where = " --domain 189";
  const CommandRun status = run_command(bin_dir() + "/graspctl map status --json" + where);
  ASSERT_EQ(status.exit_code, 0) << status.err;
  const auto j = nlohmann::json::parse(status.out);
  EXPECT_EQ(j.at("mode"), "kept");
  ASSERT_EQ(j.at("maps").size(), 1u) << status.out;
  EXPECT_EQ(j.at("maps")[0].at("stream_id"), "head");
  EXPECT_EQ(j.at("maps")[0].at("frames"), 2);
  EXPECT_GT(j.at("maps")[0].at("voxels").get<int>(), 1000);
  // graspctl status tells the kept maps' size and age too.
  const CommandRun service = run_command(bin_dir() + "/graspctl status" + where);
  EXPECT_NE(service.out.find("stream 'head': 2 frames"), std::string::npos) << service.out;
  const auto service_json = nlohmann::json::parse(run_command(bin_dir() + "/graspctl status --json" + where).out);
  EXPECT_EQ(service_json.at("map").at("maps")[0].at("voxels"), j.at("maps")[0].at("voxels"));

  const std::string bt = (dir / "head.bt").string();
  const CommandRun save = run_command(bin_dir() + "/graspctl map save " + bt + " --stream-id head" + where);
  ASSERT_EQ(save.exit_code, 0) << save.err;
  std::ifstream file(bt, std::ios::binary);
  std::string first_line;
  std::getline(file, first_line);
  EXPECT_EQ(first_line, "# Octomap OcTree binary file");
  EXPECT_GT(std::filesystem::file_size(bt), 10000u);

  // --stream is --stream-id's other name.
  const CommandRun clear = run_command(bin_dir() + "/graspctl map clear --stream head" + where);
  ASSERT_EQ(clear.exit_code, 0) << clear.err;
  EXPECT_NE(clear.out.find("cleared 'head': 2 frames"), std::string::npos) << clear.out;
  EXPECT_TRUE(nlohmann::json::parse(run_command(bin_dir() + "/graspctl map status --json" + where).out).at("maps").empty());
  const CommandRun none = run_command(bin_dir() + "/graspctl map save " + bt + " --stream-id head" + where);
  EXPECT_NE(none.exit_code, 0);
  EXPECT_NE(none.err.find("no map of stream 'head'"), std::string::npos) << none.err;
  // The next frame of the stream starts it afresh.
  ASSERT_TRUE(client().request(req, std::chrono::seconds(30)));
  const auto after = nlohmann::json::parse(run_command(bin_dir() + "/graspctl map status --json" + where).out);
  ASSERT_EQ(after.at("maps").size(), 1u);
  EXPECT_EQ(after.at("maps")[0].at("frames"), 1);
}

// With the default perception.map (frame) graspd keeps no map, and saving one says so.
TEST_F(Graspctl, MapSaveSaysWhenGraspdKeepsNoMap) {
  start(192);
  const CommandRun save = run_command(bin_dir() + "/graspctl map save " + (scratch_dir() / "x.bt").string() +
                                      " --stream-id head --domain 192");
  EXPECT_NE(save.exit_code, 0);
  EXPECT_NE(save.err.find("perception.map is 'frame'"), std::string::npos) << save.err;
  const CommandRun status = run_command(bin_dir() + "/graspctl map status --domain 192");
  EXPECT_EQ(status.exit_code, 0) << status.err;
  EXPECT_NE(status.out.find("graspd keeps no map"), std::string::npos) << status.out;
}

TEST(GraspctlAlone, StatusExitsTwoWhenNoDaemonAnswers) {
  const CommandRun r = run_command(bin_dir() + "/graspctl status --domain 110 --timeout 1");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const CommandRun w = run_command(bin_dir() + "/graspctl status --domain 110 --wait 1");
  EXPECT_EQ(w.exit_code, 2) << w.err;
}

// `graspctl request --json` prints its one object on every outcome: with no daemon to answer, it is
// the "unavailable" error (and the message on stderr), as a script parsing stdout expects.
TEST(GraspctlAlone, RequestJsonSaysUnavailableWhenNoDaemonAnswers) {
  const RequestFiles files = write_request_files(scratch_dir(), testing::make_request(testing::named_scene("box"), {}));
  const CommandRun r = run_command(bin_dir() + "/graspctl request --domain 110 --timeout 1 --json --depth " +
                                   files.depth + " --camera " + files.camera);
  EXPECT_NE(r.exit_code, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("status"), "error");
  EXPECT_EQ(j.at("error_code"), "unavailable");
  EXPECT_NE(j.at("error").get<std::string>().find("no graspd answered"), std::string::npos) << j.dump();
  EXPECT_TRUE(j.at("grasps").empty());
  EXPECT_NE(r.err.find("no graspd answered"), std::string::npos) << r.err;
  // A file it cannot read is the request's own fault: "invalid_frame", still one object.
  const CommandRun bad = run_command(bin_dir() + "/graspctl request --domain 110 --timeout 1 --json --depth " +
                                     files.camera + " --camera " + files.camera);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(bad.out).at("error_code"), "invalid_frame") << bad.out;
}

// Every --out folder is created where missing (graspd-testscene, as the README runs it).
TEST(GraspctlAlone, TestsceneCreatesItsOutputFolder) {
  const auto dir = scratch_dir() / "not" / "there" / "yet";
  const CommandRun r = run_command(bin_dir() + "/graspd-testscene --scene box --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"depth.png", "camera.json", "mask.png"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
}

}  // namespace
}  // namespace graspd::integration
