// The daemon's status without DDS: what it reports of each worker, and when it goes out.
#include <chrono>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "graspd/service/status.hpp"

namespace graspd::service {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

TEST(ServiceStatus, ReportsEachWorkerWhereItRunsAndWhatItHolds) {
  ServiceConfig config;
  config.workers = {};  // every stage joins from elsewhere
  Supervisor s(config, WorkerLaunch{}, "daemon-host", [](const WorkerSlot&, const std::string&) {});
  const auto t0 = Clock::now();
  WorkerHeartbeat h;
  h.worker = "inference";
  h.host = "gpu-a";
  h.pid = 77;
  h.instance = 0xa;
  h.connected = true;
  h.frames_served = 12;
  h.errors = 1;
  h.latency_p50_ms = 30;
  h.latency_p99_ms = 45;
  s.on_heartbeat(h, t0);
  const std::map<uint64_t, size_t> load{{0xa, 2}};
  const auto reports =
      report_workers(s, [&](uint64_t instance) { return load.at(instance); }, t0 + milliseconds(250));
  ASSERT_EQ(reports.size(), 3u);
  EXPECT_EQ(reports[0].name, "perception");
  EXPECT_EQ(reports[0].state, WorkerState::Stopped);
  EXPECT_EQ(reports[0].pid, 0);
  EXPECT_EQ(reports[0].heartbeat_age_s, -1);  // never heard
  EXPECT_FALSE(reports[0].local);
  const WorkerReport& inference = reports[1];
  EXPECT_EQ(inference.name, "inference");
  EXPECT_EQ(inference.state, WorkerState::Running);
  EXPECT_EQ(inference.host, "gpu-a");
  EXPECT_EQ(inference.pid, 77);
  EXPECT_EQ(inference.in_flight, 2u);
  EXPECT_EQ(inference.frames_served, 12u);
  EXPECT_EQ(inference.errors, 1u);
  EXPECT_EQ(inference.latency_p99_ms, 45);
  EXPECT_NEAR(inference.heartbeat_age_s, 0.25, 1e-9);
  EXPECT_FALSE(inference.lost);
  EXPECT_EQ(reports[2].name, "planner");
}

TEST(ServiceStatus, GoesOutEveryPeriodSoonAfterACountChangedAndAtOnceAfterAReset) {
  StatusSchedule schedule(1.0);
  const auto t0 = Clock::now();
  EXPECT_TRUE(schedule.due(t0, 0));  // never published
  schedule.published(t0, 0);
  EXPECT_FALSE(schedule.due(t0 + milliseconds(500), 0));
  EXPECT_TRUE(schedule.due(t0 + milliseconds(1001), 0));
  // A count changed: soon, but not within kMinInterval of the last.
  EXPECT_FALSE(schedule.due(t0 + milliseconds(50), 3));
  EXPECT_TRUE(schedule.due(t0 + StatusSchedule::kMinInterval + milliseconds(1), 3));
  schedule.published(t0 + milliseconds(200), 3);
  EXPECT_FALSE(schedule.due(t0 + milliseconds(400), 3));
  schedule.reset();  // readiness changed
  EXPECT_TRUE(schedule.due(t0 + milliseconds(400), 3));

  ServiceCounters counters;
  const uint64_t before = counters.total();
  ++counters.write_errors;
  EXPECT_NE(counters.total(), before);
}

}  // namespace
}  // namespace graspd::service
