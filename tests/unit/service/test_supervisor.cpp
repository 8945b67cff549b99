// The daemon's supervisor without DDS: real worker processes (shell scripts standing in for
// graspd-perception, -inference and -planner), heartbeats handed to it as the daemon reads them,
// and time passed in, so that deadlines and back-offs are checked without waiting for them.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "graspd/service/supervisor.hpp"

namespace graspd::service {
namespace {

using Clock = Supervisor::Clock;
using std::chrono::milliseconds;
using std::chrono::seconds;

/// A folder with graspd-<worker> scripts: each sleeps, except those named in `exiting`, which exit
/// with 3 at once.
class WorkerScripts {
 public:
  explicit WorkerScripts(const std::vector<std::string>& exiting = {}) {
    dir_ = std::filesystem::temp_directory_path() / ("graspd-supervisor-" + std::to_string(getpid()) + "-" +
                                                     std::to_string(counter_++));
    std::filesystem::create_directories(dir_);
    for (const auto& name : ServiceConfig::worker_names()) {
      const bool exits = std::find(exiting.begin(), exiting.end(), name) != exiting.end();
      const auto path = dir_ / ("graspd-" + name);
      std::ofstream(path) << "#!/bin/sh\n" << (exits ? "exit 3\n" : "exec sleep 60\n");
      chmod(path.c_str(), 0755);
    }
  }
  ~WorkerScripts() { std::filesystem::remove_all(dir_); }
  WorkerLaunch launch() const {
    WorkerLaunch l;
    l.directory = dir_.string();
    l.domain_id = 7;
    return l;
  }

 private:
  static inline int counter_ = 0;
  std::filesystem::path dir_;
};

/// The failures the supervisor reported: worker name and how.
struct Failures {
  std::vector<std::pair<std::string, std::string>> seen;
  Supervisor::WorkerFailed callback() {
    return [this](const WorkerSlot& w, const std::string& how) { seen.emplace_back(w.name, how); };
  }
};

ServiceConfig quick_config() {
  ServiceConfig c;
  c.heartbeat_timeout_s = 1.0;
  c.startup_timeout_s = 2.0;
  c.restart_backoff_initial_s = 0.5;
  c.restart_backoff_max_s = 1.5;
  c.stable_after_s = 10.0;
  return c;
}

const WorkerSlot& slot(const Supervisor& s, const std::string& name, size_t index = 0) {
  size_t seen = 0;
  for (const auto& w : s.workers()) {
    if (w.name == name && seen++ == index) return w;
  }
  throw std::runtime_error("no slot " + name);
}

WorkerHeartbeat heartbeat_of(const WorkerSlot& w, const std::string& host, uint64_t instance) {
  WorkerHeartbeat h;
  h.worker = w.name;
  h.host = host;
  h.pid = w.current_pid();
  h.instance = instance;
  h.connected = true;
  return h;
}

/// Supervises (with the clock at `now`) until `done` holds, the child processes taking real time
/// to end.
template <class Done>
bool supervise_until(Supervisor& s, Clock::time_point now, Done done) {
  const auto deadline = std::chrono::steady_clock::now() + seconds(5);
  while (std::chrono::steady_clock::now() < deadline) {
    s.supervise(now);
    if (done()) return true;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return false;
}

TEST(Supervisor, StartsTheWorkersAndIsReadyOnceEachHasSaidItIsConnected) {
  const WorkerScripts scripts;
  const ServiceConfig config = quick_config();
  Failures failures;
  Supervisor s(config, scripts.launch(), "here", failures.callback());
  const auto t0 = Clock::now();
  s.start(t0);
  ASSERT_EQ(s.workers().size(), 3u);
  for (const auto& w : s.workers()) {
    EXPECT_TRUE(w.local);
    EXPECT_EQ(w.state, WorkerState::Starting) << w.name;
    EXPECT_GT(w.current_pid(), 0) << w.name;
  }
  EXPECT_EQ(s.not_ready_reason(), "worker perception is starting");

  uint64_t instance = 100;
  for (const auto& name : ServiceConfig::worker_names()) {
    WorkerHeartbeat h = heartbeat_of(slot(s, name), "here", ++instance);
    if (name == "inference") {
      h.proposer = "gpnet";
      h.model = "gpnet.onnx";
    }
    s.on_heartbeat(h, t0 + milliseconds(100));
  }
  EXPECT_EQ(s.not_ready_reason(), "");
  EXPECT_EQ(s.inference_serving(), 1u);
  EXPECT_EQ(s.proposer(), "gpnet");
  EXPECT_EQ(s.model(), "gpnet.onnx");
  for (const auto& w : s.workers()) EXPECT_EQ(w.state, WorkerState::Running) << w.name;

  // A heartbeat of another process for a stage started here is not taken.
  WorkerHeartbeat stranger = heartbeat_of(slot(s, "planner"), "here", 999);
  stranger.pid = 1;
  s.on_heartbeat(stranger, t0 + milliseconds(200));
  EXPECT_EQ(slot(s, "planner").instance, 103u);
  s.stop();
  for (const auto& w : s.workers()) EXPECT_EQ(w.state, WorkerState::Stopped) << w.name;
  EXPECT_TRUE(failures.seen.empty());
}

TEST(Supervisor, AWorkerThatDiesIsReportedAndRestartedAfterABackOffThatDoubles) {
  const WorkerScripts scripts({"planner"});  // the planner exits at once, every time
  const ServiceConfig config = quick_config();
  Failures failures;
  Supervisor s(config, scripts.launch(), "here", failures.callback());
  const auto t0 = Clock::now();
  s.start(t0);
  ASSERT_TRUE(supervise_until(s, t0, [&] { return slot(s, "planner").state == WorkerState::Restarting; }));
  ASSERT_EQ(failures.seen.size(), 1u);
  EXPECT_EQ(failures.seen[0].first, "planner");
  EXPECT_EQ(failures.seen[0].second, "exited with 3");
  EXPECT_EQ(slot(s, "planner").restarts, 0u);
  EXPECT_FALSE(slot(s, "planner").process);
  EXPECT_EQ(s.why_not_serving(slot(s, "planner")), "worker planner is restarting");

  // Not before its back-off (0.5 s), then started again; the next back-off is twice as long.
  s.supervise(t0 + milliseconds(400));
  EXPECT_EQ(slot(s, "planner").state, WorkerState::Restarting);
  s.supervise(t0 + milliseconds(600));
  EXPECT_EQ(slot(s, "planner").restarts, 1u);
  EXPECT_EQ(slot(s, "planner").state, WorkerState::Starting);
  ASSERT_TRUE(supervise_until(s, t0 + milliseconds(600), [&] { return failures.seen.size() == 2; }));
  const auto restart_at = slot(s, "planner").restart_at;
  EXPECT_NEAR(std::chrono::duration<double>(restart_at - (t0 + milliseconds(600))).count(), 1.0, 1e-6);
  // The others never died.
  EXPECT_EQ(slot(s, "perception").restarts, 0u);
  EXPECT_EQ(slot(s, "perception").state, WorkerState::Starting);
}

TEST(Supervisor, AWorkerThatStopsSendingHeartbeatsIsKilledAndRestarted) {
  const WorkerScripts scripts;
  const ServiceConfig config = quick_config();
  Failures failures;
  Supervisor s(config, scripts.launch(), "here", failures.callback());
  const auto t0 = Clock::now();
  s.start(t0);
  uint64_t instance = 0;
  for (const auto& name : ServiceConfig::worker_names()) {
    s.on_heartbeat(heartbeat_of(slot(s, name), "here", ++instance), t0);
  }
  const int32_t hung = slot(s, "inference").current_pid();
  // The others keep beating; inference goes silent for longer than heartbeat_timeout_s.
  const auto later = t0 + milliseconds(1500);
  s.on_heartbeat(heartbeat_of(slot(s, "perception"), "here", 1), later);
  s.on_heartbeat(heartbeat_of(slot(s, "planner"), "here", 3), later);
  ASSERT_TRUE(supervise_until(s, later, [&] { return !failures.seen.empty(); }));
  EXPECT_EQ(failures.seen[0].first, "inference");
  EXPECT_EQ(failures.seen[0].second, "killed by signal 9");
  EXPECT_EQ(slot(s, "inference").state, WorkerState::Restarting);
  EXPECT_EQ(slot(s, "inference").instance, 0u);
  EXPECT_EQ(s.inference_serving(), 0u);
  s.supervise(later + milliseconds(600));
  EXPECT_EQ(slot(s, "inference").state, WorkerState::Starting);
  EXPECT_NE(slot(s, "inference").current_pid(), hung);
  EXPECT_EQ(failures.seen.size(), 1u);
}

TEST(Supervisor, RemoteWorkersJoinByTheirHeartbeatsFormAPoolAndAreLostWhenTheyStop) {
  const WorkerScripts scripts;
  ServiceConfig config = quick_config();
  config.workers = {"perception", "planner"};  // inference joins from elsewhere
  Failures failures;
  Supervisor s(config, scripts.launch(), "here", failures.callback());
  const auto t0 = Clock::now();
  s.start(t0);
  EXPECT_FALSE(slot(s, "inference").local);
  EXPECT_EQ(slot(s, "inference").current_pid(), 0);
  s.on_heartbeat(heartbeat_of(slot(s, "perception"), "here", 1), t0);
  s.on_heartbeat(heartbeat_of(slot(s, "planner"), "here", 3), t0);
  EXPECT_NE(s.not_ready_reason().find("worker inference has not joined: graspd does not start it"), std::string::npos)
      << s.not_ready_reason();
  EXPECT_NE(s.not_ready_reason().find("start graspd-inference --domain 7"), std::string::npos) << s.not_ready_reason();

  WorkerHeartbeat a;
  a.worker = "inference";
  a.host = "gpu-a";
  a.pid = 4242;
  a.instance = 0xa;
  a.connected = true;
  WorkerHeartbeat b = a;
  b.host = "gpu-b";
  b.pid = 4343;
  b.instance = 0xb;
  s.on_heartbeat(a, t0 + milliseconds(100));
  s.on_heartbeat(b, t0 + milliseconds(100));
  EXPECT_EQ(s.not_ready_reason(), "");
  EXPECT_EQ(s.inference_serving(), 2u);
  // The pool's slots are listed together, after perception.
  ASSERT_EQ(s.workers().size(), 4u);
  EXPECT_EQ(s.workers()[1].host, "gpu-a");
  EXPECT_EQ(s.workers()[2].host, "gpu-b");

  // Least loaded first; between equal loads, the one given a request longest ago.
  std::map<uint64_t, size_t> load{{0xa, 1}, {0xb, 0}};
  const auto by_load = [&](uint64_t instance) { return load[instance]; };
  EXPECT_EQ(s.assign_inference(by_load, t0 + milliseconds(200))->instance, 0xbu);
  load[0xb] = 1;
  EXPECT_EQ(s.assign_inference(by_load, t0 + milliseconds(300))->instance, 0xau);
  EXPECT_EQ(s.assign_inference(by_load, t0 + milliseconds(400))->instance, 0xbu);

  // gpu-b keeps beating, gpu-a goes silent: only gpu-a is lost, and nothing restarts it.
  const auto later = t0 + milliseconds(1200);
  s.on_heartbeat(heartbeat_of(slot(s, "perception"), "here", 1), later);
  s.on_heartbeat(heartbeat_of(slot(s, "planner"), "here", 3), later);
  s.on_heartbeat(b, later);
  s.supervise(later);
  ASSERT_EQ(failures.seen.size(), 1u);
  EXPECT_EQ(failures.seen[0].first, "inference");
  EXPECT_EQ(failures.seen[0].second, "on gpu-a (pid 4242) sent no heartbeat for 1.0 s");
  EXPECT_TRUE(slot(s, "inference", 0).lost);
  EXPECT_EQ(slot(s, "inference", 0).state, WorkerState::Stopped);
  EXPECT_EQ(s.inference_serving(), 1u);
  EXPECT_EQ(s.not_ready_reason(), "");
  // A new process takes the lost slot instead of growing the pool.
  WorkerHeartbeat c = a;
  c.pid = 5000;
  c.instance = 0xc;
  s.on_heartbeat(c, later + milliseconds(100));
  EXPECT_EQ(s.workers().size(), 4u);
  EXPECT_FALSE(slot(s, "inference", 0).lost);
  EXPECT_EQ(slot(s, "inference", 0).pid, 5000);
  s.stop();
}

}  // namespace
}  // namespace graspd::service
