// Workers anywhere (docs/deploy.md "Workers on other hosts"): graspd starts only the workers of
// --workers; a worker started by hand joins the service by its heartbeats, is reported with its
// host, and when its heartbeats stop its requests are answered and it is not restarted from here.
#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "command_line.hpp"
#include "daemon_fixture.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/testing/scenes.hpp"

namespace graspd::integration {
namespace {

using namespace std::chrono_literals;
using testing::make_request;
using testing::named_scene;

/// The executables of the processes whose parent is `pid` ("graspd-perception", ...).
std::multiset<std::string> children_of(int pid) {
  std::multiset<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    std::ifstream stat(e.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    // pid (comm) state ppid ...: comm may hold spaces, so read after its closing parenthesis.
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state;
    int ppid = 0;
    rest >> state >> ppid;
    if (ppid != pid) continue;
    const auto exe = std::filesystem::read_symlink(e.path() / "exe", ec);
    if (!ec) names.insert(exe.filename().string());
  }
  return names;
}

/// The status's entry for `name` (fails the test when there is none).
formats::WorkerInfo worker_in(const formats::StatusInfo& s, const std::string& name) {
  for (const auto& w : s.workers)
    if (w.name == name) return w;
  ADD_FAILURE() << "no worker " << name << " in the status";
  return {};
}

class RemoteWorker : public DaemonTest {
 protected:
  /// The inference worker as a user starts it on another host: by hand, on the daemon's domain.
  std::unique_ptr<service::ChildProcess> start_inference() {
    return std::make_unique<service::ChildProcess>(bin_dir() + "/graspd-inference",
                                                   std::vector<std::string>{"--domain", std::to_string(domain())});
  }

  /// Waits until the status says `done` of each of `names`; returns the last status read.
  formats::StatusInfo wait_for(const std::vector<std::string>& names,
                              const std::function<bool(const formats::WorkerInfo&)>& done) {
    formats::StatusInfo last;
    const bool ok = eventually([&] {
      auto s = client().status(2s, true);
      if (!s) return false;
      last = *s;
      return std::all_of(names.begin(), names.end(), [&](const auto& name) { return done(worker_in(last, name)); });
    });
    EXPECT_TRUE(ok) << "the status never showed the expected state of " << names.front();
    return last;
  }
};

TEST_F(RemoteWorker, JoinsByItsHeartbeatsIsReportedWithItsHostAndItsLossIsAnswered) {
  launch(175, {"--workers", "perception,planner"});
  const std::string host = host_name();
  // The daemon starts perception and the planner only; inference is awaited, not started.
  auto waiting = wait_for({"perception", "planner"}, [](const auto& w) { return w.state == "running"; });
  EXPECT_FALSE(waiting.ready);
  EXPECT_EQ(waiting.daemon_host, host);
  EXPECT_EQ(waiting.daemon_pid, daemon().pid());
  const auto absent = worker_in(waiting, "inference");
  EXPECT_EQ(absent.origin, "remote");
  EXPECT_EQ(absent.host, "");
  EXPECT_EQ(absent.pid, 0);
  EXPECT_EQ(worker_in(waiting, "perception").origin, "local");
  EXPECT_EQ(worker_in(waiting, "perception").host, host);
  EXPECT_EQ(children_of(daemon().pid()), (std::multiset<std::string>{"graspd-perception", "graspd-planner"}));
  const formats::DepthRequest req = make_request(named_scene("box"), {});
  // (Client::request waits for readiness; a frame sent now is answered by the daemon itself.)
  auto refused = client().wait_result(client().send(req), 20s);
  ASSERT_TRUE(refused) << refused.error();
  EXPECT_EQ(refused->status, "unavailable");
  EXPECT_NE(refused->message.find("worker inference has not joined"), std::string::npos) << refused->message;

  // A worker started by hand joins and serves.
  auto inference = start_inference();
  auto ready = client().wait_ready(30s);
  ASSERT_TRUE(ready) << ready.error();
  auto joined = client().status(5s, true);
  ASSERT_TRUE(joined) << joined.error();
  const auto remote = worker_in(*joined, "inference");
  EXPECT_EQ(remote.origin, "remote");
  EXPECT_EQ(remote.host, host);
  EXPECT_EQ(remote.pid, inference->pid());
  EXPECT_FALSE(remote.lost);
  EXPECT_GE(remote.heartbeat_age_s, 0);
  auto served = client().request(req, 20s);
  ASSERT_TRUE(served) << served.error();
  EXPECT_TRUE(served->ok) << served->message;
  const auto shown = run_command(bin_dir() + "/graspctl status --domain 175");
  EXPECT_NE(shown.out.find("on " + host + " (remote)"), std::string::npos) << shown.out;
  const auto json = nlohmann::json::parse(run_command(bin_dir() + "/graspctl status --json --domain 175").out);
  EXPECT_EQ(json["workers"][1]["origin"], "remote");
  EXPECT_EQ(json["workers"][1]["host"], host);

  // Hung: its heartbeats stop. The request it holds is answered, it is reported lost, and graspd
  // starts no inference worker of its own.
  inference->signal(SIGSTOP);
  const uint64_t held = client().send(req);
  auto failed = client().wait_result(held, 20s);
  ASSERT_TRUE(failed) << failed.error();
  EXPECT_EQ(failed->status, "worker_failed");
  EXPECT_NE(failed->message.find("worker inference on " + host), std::string::npos) << failed->message;
  auto lost = wait_for({"inference"}, [](const auto& w) { return w.lost; });
  EXPECT_FALSE(lost.ready);
  EXPECT_EQ(worker_in(lost, "inference").state, "stopped");
  EXPECT_EQ(worker_in(lost, "inference").restarts, 0u);
  EXPECT_EQ(children_of(daemon().pid()), (std::multiset<std::string>{"graspd-perception", "graspd-planner"}));
  auto refused_lost = client().wait_result(client().send(req), 20s);
  ASSERT_TRUE(refused_lost) << refused_lost.error();
  EXPECT_EQ(refused_lost->status, "unavailable");
  EXPECT_NE(refused_lost->message.find("worker inference on " + host + " was lost"), std::string::npos)
      << refused_lost->message;

  // Its heartbeats come back: it joins again.
  inference->signal(SIGCONT);
  ready = client().wait_ready(30s);
  ASSERT_TRUE(ready) << ready.error();
  EXPECT_EQ(worker_in(*ready, "inference").pid, inference->pid());
  served = client().request(req, 20s);
  ASSERT_TRUE(served) << served.error();
  EXPECT_TRUE(served->ok) << served->message;

  // Killed and replaced by another process (as systemd on its host would): that one joins.
  const int old_pid = inference->pid();
  inference->signal(SIGKILL);
  wait_for({"inference"}, [](const auto& w) { return w.lost; });
  inference = start_inference();
  ready = client().wait_ready(30s);
  ASSERT_TRUE(ready) << ready.error();
  EXPECT_EQ(worker_in(*ready, "inference").pid, inference->pid());
  EXPECT_NE(inference->pid(), old_pid);
  served = client().request(req, 20s);
  ASSERT_TRUE(served) << served.error();
  EXPECT_TRUE(served->ok) << served->message;

  // The daemon stops only what it started.
  daemon().stop(5000ms);
  EXPECT_FALSE(inference->poll()) << "graspd stopped a worker it did not start";
}

// --workers none: every worker joins from outside (here: three processes started by hand).
TEST_F(RemoteWorker, WithNoLocalWorkersAllThreeJoinAndServe) {
  launch(176, {"--workers", "none"});
  std::vector<std::unique_ptr<service::ChildProcess>> workers;
  for (const char* name : {"perception", "inference", "planner"}) {
    workers.push_back(std::make_unique<service::ChildProcess>(
        bin_dir() + "/graspd-" + name, std::vector<std::string>{"--domain", std::to_string(domain())}));
  }
  auto ready = client().wait_ready(30s);
  ASSERT_TRUE(ready) << ready.error();
  EXPECT_TRUE(children_of(daemon().pid()).empty());
  auto status = client().status(5s, true);
  ASSERT_TRUE(status) << status.error();
  for (size_t i = 0; i < workers.size(); ++i) {
    EXPECT_EQ(status->workers[i].origin, "remote") << status->workers[i].name;
    EXPECT_EQ(status->workers[i].pid, workers[i]->pid()) << status->workers[i].name;
  }
  auto served = client().request(make_request(named_scene("box"), {}), 20s);
  ASSERT_TRUE(served) << served.error();
  EXPECT_TRUE(served->ok) << served->message;
}

/// The inference workers of a status, in its order.
std::vector<formats::WorkerInfo> inference_pool(const formats::StatusInfo& s) {
  std::vector<formats::WorkerInfo> pool;
  for (const auto& w : s.workers)
    if (w.name == "inference") pool.push_back(w);
  return pool;
}

/// Sends `n` requests one after another; each must be served.
void serve_one_after_another(client::Client& c, int n) {
  for (int i = 0; i < n; ++i) {
    auto r = c.request(make_request(named_scene("box"), {}), 20s);
    ASSERT_TRUE(r) << r.error();
    ASSERT_TRUE(r->ok) << r->message;
  }
}

/// Waits until the pool's workers report `each` frames served each (heartbeats carry the count).
void expect_each_served(client::Client& c, size_t workers, uint64_t each) {
  std::vector<formats::WorkerInfo> pool;
  const bool shared = eventually([&] {
    auto s = c.status(2s, true);
    if (!s) return false;
    pool = inference_pool(*s);
    return pool.size() == workers &&
           std::all_of(pool.begin(), pool.end(), [&](const auto& w) { return w.frames_served == each; });
  });
  EXPECT_TRUE(shared) << "the requests were not shared evenly";
  for (const auto& w : pool) EXPECT_EQ(w.frames_served, each) << "inference pid " << w.pid;
}

class InferencePool : public DaemonTest {};

// Two inference workers started here share the requests: one after another, each goes to the
// worker given one longest ago. A hung worker loses only the request it held: the other worker's
// is served, and graspd restarts the hung one.
TEST_F(InferencePool, TwoLocalWorkersShareTheRequestsAndAHungOneLosesOnlyItsOwn) {
  start(178, {"--inference-workers", "2"});
  std::vector<formats::WorkerInfo> pool;
  ASSERT_TRUE(eventually([&] {
    auto s = client().status(2s, true);
    if (!s) return false;
    pool = inference_pool(*s);
    return pool.size() == 2 && std::all_of(pool.begin(), pool.end(), [](const auto& w) { return w.state == "running"; });
  })) << "graspd did not start two inference workers";
  EXPECT_NE(pool[0].pid, pool[1].pid);
  EXPECT_EQ(children_of(daemon().pid()),
            (std::multiset<std::string>{"graspd-perception", "graspd-inference", "graspd-inference",
                                        "graspd-planner"}));
  serve_one_after_another(client(), 4);
  expect_each_served(client(), 2, 2);

  // Two requests at once: one to each worker. The first worker is hung.
  const int hung = pool[0].pid;
  ASSERT_EQ(kill(hung, SIGSTOP), 0);
  const formats::DepthRequest req = make_request(named_scene("box"), {});
  const uint64_t a = client().send(req), b = client().send(req);
  auto ra = client().wait_result(a, 30s), rb = client().wait_result(b, 30s);
  ASSERT_TRUE(ra) << ra.error();
  ASSERT_TRUE(rb) << rb.error();
  const formats::Result& lost = ra->ok ? *rb : *ra;
  const formats::Result& served = ra->ok ? *ra : *rb;
  EXPECT_TRUE(served.ok) << served.message;
  EXPECT_EQ(lost.status, "worker_failed") << lost.message;
  EXPECT_NE(lost.message.find("inference"), std::string::npos) << lost.message;

  auto ready = client().wait_ready(30s);
  ASSERT_TRUE(ready) << ready.error();
  const auto restarted = eventually([&] {
    auto s = client().status(2s, true);
    if (!s) return false;
    const auto p = inference_pool(*s);
    return p.size() == 2 && p[0].state == "running" && p[0].pid != hung && p[0].restarts == 1 &&
           p[1].pid == pool[1].pid;
  });
  EXPECT_TRUE(restarted) << "the hung worker was not replaced, or the other one was touched";
  serve_one_after_another(client(), 2);
}

// Inference left out of --workers: any number of inference workers join, from any host, and share
// the requests; one that stops is reported lost and the others keep serving.
TEST_F(InferencePool, WorkersStartedByHandJoinThePoolAndShareTheRequests) {
  launch(179, {"--workers", "perception,planner"});
  std::vector<std::unique_ptr<service::ChildProcess>> pool;
  for (int i = 0; i < 2; ++i) {
    pool.push_back(std::make_unique<service::ChildProcess>(
        bin_dir() + "/graspd-inference", std::vector<std::string>{"--domain", std::to_string(domain())}));
  }
  ASSERT_TRUE(eventually([&] {
    auto s = client().status(2s, true);
    if (!s) return false;
    const auto p = inference_pool(*s);
    return s->ready && p.size() == 2 &&
           std::all_of(p.begin(), p.end(), [](const auto& w) { return w.state == "running"; });
  })) << "the two inference workers did not both join";
  ASSERT_TRUE(client().wait_ready(30s));
  serve_one_after_another(client(), 4);
  expect_each_served(client(), 2, 2);

  pool[1]->signal(SIGKILL);
  ASSERT_TRUE(eventually([&] {
    auto s = client().status(2s, true);
    if (!s) return false;
    const auto p = inference_pool(*s);
    const auto lost = std::count_if(p.begin(), p.end(), [](const auto& w) { return w.lost; });
    const auto alive = std::count_if(p.begin(), p.end(), [&](const auto& w) {
      return !w.lost && w.state == "running" && w.pid == pool[0]->pid();
    });
    return s->ready && p.size() == 2 && lost == 1 && alive == 1;
  })) << "the killed worker was not reported lost while the other serves";
  serve_one_after_another(client(), 2);
}

/// Three network namespaces joined by a bridge (scripts/netns-lab.sh): the daemon in the first, a
/// remote inference worker in the second, the client in the third, each with its own network
/// stack, talking over their veth interfaces with a shipped Cyclone profile (the parameter).
class NetworkNamespaces : public ::testing::TestWithParam<std::pair<const char*, uint32_t>> {
 protected:
  void SetUp() override {
    const auto& [profile, domain] = GetParam();
    domain_ = domain;
    lab_ = domain == 180 ? "gpuni" : "gpmul";
    dir_ = scratch_dir();
    const auto ip = run_command("command -v ip");
    ip_ = ip.out.substr(0, ip.out.find('\n'));
    const auto up = run_command(script() + " up " + lab_ + " 3 " + GRASPD_SOURCE_DIR + "/deploy/" + profile + " " +
                                dir_.string());
    if (up.exit_code == 3 || ip_.empty()) GTEST_SKIP() << "no network namespaces here: " << up.err;
    ASSERT_EQ(up.exit_code, 0) << up.err;
    made_ = true;
  }
  void TearDown() override {
    processes_.clear();  // stopped before their namespaces go
    if (made_) run_command(script() + " down " + lab_);
  }

  static std::string script() { return std::string(GRASPD_SOURCE_DIR) + "/scripts/netns-lab.sh"; }
  std::string ns(int i) const { return lab_ + "-" + std::to_string(i); }
  std::string profile_of(int i) const { return "file://" + (dir_ / (ns(i) + ".xml")).string(); }

  /// Starts one of graspd's programs in namespace `i` (`ip netns exec` runs it in its own place:
  /// the pid is the program's).
  service::ChildProcess& start_in(int i, const std::string& program, std::vector<std::string> args) {
    args.insert(args.begin(), {"netns", "exec", ns(i), bin_dir() + "/" + program, "--domain", std::to_string(domain_)});
    processes_.push_back(std::make_unique<service::ChildProcess>(
        ip_, args, std::vector<std::string>{"CYCLONEDDS_URI=" + profile_of(i)}));
    return *processes_.back();
  }

  /// graspctl with its arguments, run in namespace `i`.
  CommandRun graspctl_in(int i, const std::string& args) {
    return run_command(ip_ + " netns exec " + ns(i) + " env CYCLONEDDS_URI=" + profile_of(i) + " " + bin_dir() +
                       "/graspctl " + args + " --domain " + std::to_string(domain_));
  }

  uint32_t domain_ = 0;
  std::string lab_, ip_;
  std::filesystem::path dir_;
  bool made_ = false;
  std::vector<std::unique_ptr<service::ChildProcess>> processes_;
};

TEST_P(NetworkNamespaces, DaemonRemoteInferenceAndClientEachInTheirOwnNamespace) {
  start_in(0, "graspd", {"--workers", "perception,planner"});
  auto& inference = start_in(1, "graspd-inference", {});
  const auto status = graspctl_in(2, "status --wait 60 --json");
  ASSERT_EQ(status.exit_code, 0) << status.out << status.err;
  const auto s = nlohmann::json::parse(status.out);
  ASSERT_EQ(s["workers"][1]["name"], "inference");
  EXPECT_EQ(s["workers"][1]["origin"], "remote");
  EXPECT_EQ(s["workers"][1]["pid"], inference.pid());

  const RequestFiles files = write_request_files(dir_, make_request(named_scene("box"), {}));
  const std::string request = "request --depth " + files.depth + " --camera " + files.camera + " --json --timeout 30";
  const auto served = graspctl_in(2, request);
  ASSERT_EQ(served.exit_code, 0) << served.out << served.err;
  EXPECT_EQ(nlohmann::json::parse(served.out)["status"], "ok");
  EXPECT_FALSE(nlohmann::json::parse(served.out)["grasps"].empty());

  // The remote worker hangs with a request in flight, then is killed: the request is answered.
  inference.signal(SIGSTOP);
  const auto failed = graspctl_in(2, request);
  EXPECT_EQ(failed.exit_code, 1) << failed.out << failed.err;
  EXPECT_EQ(nlohmann::json::parse(failed.out)["error_code"], "worker_failed") << failed.out;
  inference.signal(SIGKILL);
  const auto after = graspctl_in(2, "status --json");
  EXPECT_EQ(after.exit_code, 1) << "not ready without its inference worker: " << after.out;
  EXPECT_EQ(nlohmann::json::parse(after.out)["workers"][1]["lost"], true) << after.out;
}

INSTANTIATE_TEST_SUITE_P(ShippedProfiles, NetworkNamespaces,
                         ::testing::Values(std::pair<const char*, uint32_t>{"cyclonedds-unicast.xml", 180},
                                           std::pair<const char*, uint32_t>{"cyclonedds-multicast.xml", 181}),
                         [](const auto& param_info) {
                           return std::string(param_info.param.second == 180 ? "unicast" : "multicast");
                         });

TEST(GraspdWorkersOption, AnUnknownWorkerStopsGraspdWithTheReason) {
  const auto run = run_command(bin_dir() + "/graspd --domain 177 --workers perception,gpu");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("unknown worker 'gpu'"), std::string::npos) << run.err;
}


// Several daemons on one domain (docs/deploy.md "Several daemons on one domain"): each has its own
// service name; its workers and clients take the same one and see nothing of the other service.
class SeveralDaemons : public ::testing::Test {
 protected:
  static constexpr uint32_t kDomain = 183;      // two services
  static constexpr uint32_t kTwinDomain = 186;  // one service, two daemons (tests run in parallel)

  /// One robot's service: its daemon (perception and planner started by it), an inference worker
  /// started by hand as on an inference host, and a client.
  struct Robot {
    explicit Robot(const std::string& service_name, uint32_t domain_id = kDomain)
        : domain(domain_id),
          name(service_name),
          daemon(bin_dir() + "/graspd", args({"--workers", "perception,planner"})),
          inference(std::make_unique<service::ChildProcess>(bin_dir() + "/graspd-inference", args({}))),
          user(domain_id, "", service_name) {}
    ~Robot() {
      if (inference) inference->signal(SIGCONT);
      if (inference) inference->stop(std::chrono::milliseconds(5000));
      daemon.stop(std::chrono::milliseconds(5000));
    }
    std::vector<std::string> args(std::vector<std::string> extra) const {
      const std::vector<std::string> place = place_args(domain, name);
      extra.insert(extra.begin(), place.begin(), place.end());
      return extra;
    }
    uint32_t domain;
    std::string name;
    service::ChildProcess daemon;
    std::unique_ptr<service::ChildProcess> inference;
    client::Client user;  ///< a client of this service
  };

  /// A fresh status of `robot`'s service (fails the test when none arrives).
  static formats::StatusInfo status_of(Robot& robot) {
    auto s = robot.user.status(5s, true);
    EXPECT_TRUE(s) << s.error();
    return s ? *s : formats::StatusInfo{};
  }
};

TEST_F(SeveralDaemons, EachAnswersOnlyItsOwnClientsAndKeepsItsOwnWorkers) {
  Robot a("robot-a"), b("robot-b");
  for (Robot* r : {&a, &b}) {
    auto ready = r->user.wait_ready(60s);
    ASSERT_TRUE(ready) << r->name << ": " << ready.error();
  }
  // Each daemon took the inference worker of its own service, and no other.
  for (Robot* r : {&a, &b}) {
    const auto s = status_of(*r);
    EXPECT_EQ(s.daemon_pid, r->daemon.pid()) << r->name;
    const auto inference = worker_in(s, "inference");
    EXPECT_EQ(inference.origin, "remote");
    EXPECT_EQ(inference.pid, r->inference->pid()) << r->name;
    EXPECT_EQ(std::count_if(s.workers.begin(), s.workers.end(), [](const auto& w) { return w.name == "inference"; }),
              1)
        << r->name << ": the other service's inference worker joined this one";
  }

  // One request each: each daemon received exactly its own client's.
  const formats::DepthRequest req = make_request(named_scene("box"), {});
  for (Robot* r : {&a, &b}) {
    auto served = r->user.request(req, 20s);
    ASSERT_TRUE(served) << r->name << ": " << served.error();
    EXPECT_TRUE(served->ok) << r->name << ": " << served->message;
  }
  for (Robot* r : {&a, &b}) {
    EXPECT_EQ(status_of(*r).requests_received, 1u) << r->name << " received the other service's frame";
  }

  // A client of the unnamed service on the domain finds no daemon, and says where it looked.
  client::Client unnamed(kDomain);
  const auto none = unnamed.status(3s);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().find("no graspd answered on domain 183 within"), std::string::npos) << none.error();
  const auto shown = run_command(bin_dir() + "/graspctl status --domain 183 --service robot-b");
  EXPECT_EQ(shown.exit_code, 0) << shown.out << shown.err;
  EXPECT_NE(shown.out.find("on domain 183, service robot-b: ready"), std::string::npos) << shown.out;
  const auto elsewhere = run_command(bin_dir() + "/graspctl status --domain 183 --service robot-c --timeout 2");
  EXPECT_EQ(elsewhere.exit_code, 2);
  EXPECT_NE(elsewhere.err.find("domain 183, service robot-c"), std::string::npos) << elsewhere.err;

  // Robot a's inference worker hangs: a's request is answered worker_failed, b serves on.
  a.inference->signal(SIGSTOP);
  auto failed = a.user.wait_result(a.user.send(req), 20s);
  ASSERT_TRUE(failed) << failed.error();
  EXPECT_EQ(failed->status, "worker_failed");
  auto served = b.user.request(req, 20s);
  ASSERT_TRUE(served) << served.error();
  EXPECT_TRUE(served->ok) << served->message;
  const auto b_status = status_of(b);
  EXPECT_TRUE(b_status.ready);
  EXPECT_FALSE(worker_in(b_status, "inference").lost);
  EXPECT_TRUE(eventually([&] { return worker_in(status_of(a), "inference").lost; }));
}

TEST_F(SeveralDaemons, ASecondDaemonWithTheSameServiceNameIsReportedAsAnError) {
  Robot a("robot-a", kTwinDomain);
  auto ready = a.user.wait_ready(60s);
  ASSERT_TRUE(ready) << ready.error();
  // A user starts another daemon with the same name: it runs (it may be a deliberate standby for a
  // moment), and says what is wrong until it is stopped.
  const auto twin = run_command("timeout --preserve-status -s TERM 8 " + bin_dir() +
                                "/graspd --workers none --domain 186 --service robot-a");
  EXPECT_EQ(twin.exit_code, 0) << "graspd stops cleanly on SIGTERM: " << twin.err;
  EXPECT_NE(twin.err.find("another graspd (on " + host_name() + ", pid " + std::to_string(a.daemon.pid()) +
                          ") serves domain 186, service robot-a too"),
            std::string::npos)
      << twin.err;
}

}  // namespace
}  // namespace graspd::integration
