// graspd under more load than it can serve, and under faults (docs/reliability.md):
// real daemon, real workers, several real clients streaming frames over DDS.
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "daemon_fixture.hpp"
#include "graspd/bench/chaos.hpp"
#include "graspd/bench/load.hpp"
#include "graspd/bench/soak.hpp"
#include "graspd/testing/scenes.hpp"
#include "graspd/testing/scratch_dir.hpp"

namespace graspd::integration {
namespace {

using namespace std::chrono_literals;
using testing::make_request;
using testing::named_scene;

class Overload : public DaemonTest {};
class Chaos : public DaemonTest {};
class Soak : public DaemonTest {};

std::vector<formats::DepthRequest> box_frames() {
  return {make_request(named_scene("box"), {}), make_request(named_scene("box", 1.2), {}),
          make_request(named_scene("cylinder"), {})};
}

/// Every frame was sent, and every answer is one of `allowed`, one per request, none lost, none
/// twice, none to a request nobody sent.
void expect_every_request_answered_once(const bench::LoadReport& r, const std::set<std::string>& allowed) {
  EXPECT_GT(r.sent, 0u);
  EXPECT_EQ(r.send_failed, 0u);
  for (const auto& e : r.errors) ADD_FAILURE() << e;
  EXPECT_EQ(r.answered, r.sent);
  EXPECT_EQ(r.lost, 0u);
  EXPECT_EQ(r.duplicated, 0u);
  EXPECT_EQ(r.foreign, 0u);
  for (const auto& [status, n] : r.by_status) EXPECT_TRUE(allowed.count(status)) << n << " answered " << status;
  for (const auto& e : r.examples) std::cout << "  example answer: " << e << "\n";
}

// Three cameras at 30 fps each are far more than graspd serves on two cores: a frame waiting for
// the pipeline is replaced by its stream's next one and answered "skipped"; nothing is refused
// (three streams hold at most three waiting frames), nothing is lost, and the status never
// reports more requests held than service.max_in_flight.
TEST_F(Overload, ThreeStreamsAt30FpsAreServedNewestFirstAndEveryFrameIsAnswered) {
  start(165);
  bench::LoadOptions load;
  load.domain = 165;
  load.clients = 3;
  load.fps = 30;
  load.duration = 6s;
  load.frames = box_frames();
  uint32_t most_held = 0;
  client::Client observer(165);
  const auto report = bench::run_load(load, [&](double) {
    if (auto s = observer.status(0s)) most_held = std::max(most_held, s->in_flight);
  });
  expect_every_request_answered_once(report, {"ok", "skipped"});
  EXPECT_GT(report.count("skipped"), 0u);
  EXPECT_GE(report.count("ok"), 3u);
  EXPECT_GT(most_held, 0u);
  EXPECT_LE(most_held, 3u + 2u);  // one waiting per stream + service.pipeline_depth in the pipeline
}

// Frames of no stream are never replaced: beyond service.max_in_flight they are refused at once
// with "unavailable" and a message that says why; the ones held are all served.
TEST_F(Overload, FramesOfNoStreamBeyondMaxInFlightAreRefusedUnavailable) {
  const auto config = testing::scratch_dir() / "small.yaml";
  std::ofstream(config.string()) << "service:\n  max_in_flight: 3\n  pipeline_depth: 1\n";
  start(166, {"--config", config.string()});
  const auto frame = make_request(named_scene("box"), {});
  std::vector<uint64_t> ids;
  for (int i = 0; i < 12; ++i) ids.push_back(client().send(frame));
  int ok = 0, refused = 0;
  for (const uint64_t id : ids) {
    auto r = client().wait_result(id, 60s);
    ASSERT_TRUE(r) << r.error();
    if (r->ok) {
      ++ok;
    } else {
      EXPECT_EQ(r->status, "unavailable") << r->message;
      EXPECT_NE(r->message.find("overloaded"), std::string::npos) << r->message;
      EXPECT_NE(r->message.find("service.max_in_flight"), std::string::npos) << r->message;
      ++refused;
    }
  }
  EXPECT_GE(ok, 3);
  EXPECT_GT(refused, 0);
  // The service goes on serving.
  auto next = client().request(frame, 30s);
  ASSERT_TRUE(next) << next.error();
  EXPECT_TRUE(next->ok) << next->message;
}

// Workers killed, terminated and hung at random while three clients stream: every request gets
// exactly one answer (served, skipped, or an error status), and graspd is ready again after each
// fault.
TEST_F(Chaos, EveryRequestIsAnsweredOnceWhileWorkersAreKilledAndHung) {
  start(167);
  bench::ChaosOptions chaos;
  chaos.load.domain = 167;
  chaos.load.clients = 3;
  chaos.load.fps = 4;
  chaos.load.duration = 40s;
  chaos.load.drain = 30s;
  chaos.load.frames = box_frames();
  chaos.seed = 7;
  chaos.hang_max_s = 5.0;
  const auto report = bench::run_chaos(chaos);
  expect_every_request_answered_once(report.load, {"ok", "skipped", "unavailable", "worker_failed", "timeout"});
  EXPECT_GT(report.load.count("ok"), 0u);
  EXPECT_GE(report.faults.size(), 4u);
  EXPECT_TRUE(report.recovered()) << report.to_json()["faults"].dump();
  std::set<std::string> kinds;
  for (const auto& f : report.faults) kinds.insert(f.kind);
  EXPECT_EQ(kinds.size(), 3u) << "kill, term and hang each at least once";
  // After the last fault the service still serves.
  auto next = client().request(box_frames().front(), 30s);
  ASSERT_TRUE(next) << next.error();
  EXPECT_TRUE(next->ok) << next->message;
}

// Two minutes at the rate graspd sustains: no error, no worker restarted, no descriptor more at
// the end than after the warm-up, and no memory growth beyond noise in any process: the floor of
// the last 30 s at most 3 MB or 10 % (whichever is more) above the floor of the 30 s after the
// warm-up. On a busy 2-core machine a worker's floor moves by up to 2 MB between such windows, and
// the planner's heap still settles for minutes (the hour-long soak: flat after 10 minutes); a leak
// of 2 KB per frame or more shows.
TEST_F(Soak, TwoMinutesAtTheSustainableRateGrowNothing) {
  start(172);
  bench::SoakOptions soak;
  soak.load.domain = 172;
  soak.load.clients = 1;
  soak.load.closed_loop = true;
  soak.load.fps = 1000;
  soak.load.duration = 120s;
  soak.load.frames = bench::scene_frames("tabletop", 1, 6);
  soak.warmup_s = 30;
  soak.daemon_pid = daemon().pid();
  const auto dir = testing::scratch_dir();
  soak.csv = (dir / "soak.csv").string();
  soak.png = (dir / "soak.png").string();
  const auto report = bench::run_soak(soak);
  EXPECT_EQ(report.errors, 0u) << report.to_json()["load"]["examples"].dump();
  for (const auto& e : report.load.errors) ADD_FAILURE() << e;
  EXPECT_GT(report.load.count("ok"), 20u);
  ASSERT_EQ(report.processes.size(), 4u);  // graspd and its three workers
  for (const auto& p : report.processes) {
    SCOPED_TRACE(p.name);
    EXPECT_EQ(p.restarts, 0u);
    EXPECT_LE(p.fds_end, p.fds_start);
    EXPECT_LT(p.rss_end_mb - p.rss_start_mb, std::max(3.0, 0.1 * p.rss_start_mb))
        << p.rss_start_mb << " MB after the warm-up, " << p.rss_end_mb << " MB at the end";
  }
  EXPECT_TRUE(std::filesystem::exists(soak.csv));
  EXPECT_TRUE(std::filesystem::exists(soak.png));
}

}  // namespace
}  // namespace graspd::integration
