// graspd under DDS Security (deploy/secure/, docs/security.md): the real daemon and workers, each
// with its own identity, and clients with valid, missing, foreign and insufficient credentials.
#include <chrono>
#include <filesystem>
#include <memory>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "command_line.hpp"
#include "daemon_fixture.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/service/child_process.hpp"
#include "graspd/testing/scenes.hpp"

namespace graspd::integration {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

class Security : public ::testing::Test {
 protected:
  /// Makes test credentials (with the "rogue" and "outsider" identities) and starts graspd under
  /// the secure profile as identity "graspd"; waits until a valid client sees it ready.
  /// `service`: graspd --service, the credentials' --services, and the service graspctl talks to.
  /// `remote_inference`: graspd starts perception and the planner only; the inference worker is
  /// started here, by hand as on another host, with its own identity.
  void start(uint32_t domain, const std::string& service = "", bool remote_inference = false) {
    domain_ = domain;
    service_ = service;
    dir_ = scratch_dir();
    credentials_ = dir_ / "credentials";
    const std::string services = service.empty() ? "" : " --services " + service;
    const auto made = run_command(std::string(GRASPD_SOURCE_DIR) +
                                  "/deploy/secure/make-credentials.sh --rogue --outsider" + services + " " +
                                  credentials_.string());
    ASSERT_EQ(made.exit_code, 0) << made.out << made.err;
    std::vector<std::string> args = place_args(domain, service);
    const auto as = [&](const std::string& identity) {
      return std::vector<std::string>{"CYCLONEDDS_URI=" + profile(), "GRASPD_SECURE_DIR=" + credentials_.string(),
                                      "GRASPD_IDENTITY=" + identity};
    };
    if (remote_inference) {
      args.insert(args.end(), {"--workers", "perception,planner"});
      inference_ = std::make_unique<service::ChildProcess>(bin_dir() + "/graspd-inference", place_args(domain, service),
                                                           as("inference"));
    }
    daemon_ = std::make_unique<service::ChildProcess>(bin_dir() + "/graspd", args, as("graspd"));
    const auto ready = graspctl("client", "status --wait 60 --json");
    ASSERT_EQ(ready.exit_code, 0) << ready.out << ready.err;
    files_ = write_request_files(dir_, testing::make_request(testing::named_scene("box"), {}));
  }

  void TearDown() override {
    if (daemon_) daemon_->stop(std::chrono::milliseconds(5000));
    if (inference_) inference_->stop(std::chrono::milliseconds(5000));
  }

  static std::string profile() { return "file://" + std::string(GRASPD_SOURCE_DIR) + "/deploy/secure/cyclonedds-secure.xml"; }

  /// graspctl as `identity` ("" = without any security configuration), for the service of start()
  /// unless `args` names one.
  CommandRun graspctl(const std::string& identity, std::string args) const {
    if (!service_.empty() && args.find("--service") == std::string::npos) args += " --service " + service_;
    std::string env;
    if (!identity.empty()) {
      env = "CYCLONEDDS_URI=" + profile() + " GRASPD_SECURE_DIR=" + credentials_.string() + " GRASPD_IDENTITY=" + identity +
            " ";
    }
    return run_command(env + bin_dir() + "/graspctl " + args + " --domain " + std::to_string(domain_));
  }

  std::string request_args(double timeout_s) const {
    return "request --depth " + files_.depth + " --camera " + files_.camera + " --json --timeout " +
           std::to_string(timeout_s);
  }

  /// The requests graspd received, as a valid client reads them.
  uint64_t requests_received() const {
    const auto s = graspctl("client", "status --json");
    EXPECT_EQ(s.exit_code, 0) << s.out << s.err;
    return s.exit_code == 0 ? nlohmann::json::parse(s.out).value("requests_received", uint64_t{0}) : 0;
  }

  /// What `identity` ("" = no security) sees of graspd's results while a valid client is served:
  /// `graspctl watch` for 10 s, started before the request.
  std::string watch_while_served(const std::string& identity) {
    const fs::path out = dir_ / ("watch_" + identity + ".txt");
    std::vector<std::string> env;
    if (!identity.empty()) {
      env = {"CYCLONEDDS_URI=" + profile(), "GRASPD_SECURE_DIR=" + credentials_.string(), "GRASPD_IDENTITY=" + identity};
    }
    service::ChildProcess watcher("/bin/sh",
                                  {"-c", "exec timeout 10 " + bin_dir() + "/graspctl watch --json --domain " +
                                             std::to_string(domain_) + " > " + out.string() + " 2>&1"},
                                  env);
    // A refused participant matches nothing, so there is no readiness to wait for: give it the
    // time a valid one needs to discover graspd (a secure handshake takes ~0.3 s) several times over.
    std::this_thread::sleep_for(3s);
    const auto served = graspctl("client", request_args(30));
    EXPECT_EQ(served.exit_code, 0) << served.out << served.err;
    EXPECT_TRUE(eventually([&] { return watcher.poll().has_value(); }, 20s)) << "graspctl watch did not end";
    std::ifstream in(out);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  uint32_t domain_ = 0;
  std::string service_;
  fs::path dir_, credentials_;
  RequestFiles files_;
  std::unique_ptr<service::ChildProcess> daemon_, inference_;
};

// A client with valid credentials is served: status, and a frame answered with grasps (the
// workers, each under its own identity, did their part).
TEST_F(Security, AClientWithValidCredentialsIsServed) {
  start(168);
  const auto status = graspctl("client", "status --json");
  ASSERT_EQ(status.exit_code, 0) << status.err;
  const auto s = nlohmann::json::parse(status.out);
  EXPECT_TRUE(s["ready"].get<bool>());
  const auto r = graspctl("client", request_args(30));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto result = nlohmann::json::parse(r.out);
  EXPECT_EQ(result["status"], "ok") << r.out;
  EXPECT_FALSE(result["grasps"].empty());
  EXPECT_EQ(requests_received(), 1u);
  // The watcher the refused cases use sees a valid client's result when it may.
  const auto seen = watch_while_served("client");
  EXPECT_NE(seen.find("request_id"), std::string::npos) << seen;
}

// A participant without any security configuration sees no graspd, cannot send it a frame, and
// does not see the results a valid client gets.
TEST_F(Security, AParticipantWithoutCredentialsCanNeitherSendNorRead) {
  start(169);
  const auto status = graspctl("", "status --timeout 5");
  EXPECT_EQ(status.exit_code, 2) << status.out << status.err;
  EXPECT_NE(status.err.find("no graspd answered"), std::string::npos) << status.err;
  const auto r = graspctl("", request_args(5));
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_EQ(requests_received(), 0u) << "a frame of an unauthenticated participant reached graspd";
  const auto seen = watch_while_served("");
  EXPECT_EQ(seen.find("request_id"), std::string::npos) << seen;
}

// A certificate from another identity CA fails the handshake: nothing is matched either way.
TEST_F(Security, ACertificateFromAnotherCaIsRefused) {
  start(170);
  const auto status = graspctl("rogue", "status --timeout 5");
  EXPECT_EQ(status.exit_code, 2) << status.out << status.err;
  const auto r = graspctl("rogue", request_args(5));
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_EQ(requests_received(), 0u) << "a frame of a participant with a foreign certificate reached graspd";
  const auto seen = watch_while_served("rogue");
  EXPECT_EQ(seen.find("request_id"), std::string::npos) << seen;
}

// A valid certificate whose permissions do not name graspd's topics: the topics cannot even be
// created, and graspctl says why.
TEST_F(Security, PermissionsWithoutTheTopicsAllowNothing) {
  start(171);
  const auto status = graspctl("outsider", "status --timeout 5");
  EXPECT_NE(status.exit_code, 0) << status.out;
  EXPECT_NE(status.err.find("Not Allowed By Security"), std::string::npos) << status.err;
  const auto r = graspctl("outsider", request_args(5));
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_NE(r.err.find("Not Allowed By Security"), std::string::npos) << r.err;
  EXPECT_EQ(requests_received(), 0u) << "a frame of a participant without permissions reached graspd";
  const auto seen = watch_while_served("outsider");
  EXPECT_EQ(seen.find("request_id"), std::string::npos) << seen;
}

// A worker started by hand (as on another host) authenticates as itself and joins: the daemon
// reports it remote and a valid client is served through it.
TEST_F(Security, ARemoteWorkerWithItsOwnIdentityJoinsAndServes) {
  start(187, "", true);
  const auto status = graspctl("client", "status --json");
  ASSERT_EQ(status.exit_code, 0) << status.out << status.err;
  const auto s = nlohmann::json::parse(status.out);
  ASSERT_EQ(s["workers"].size(), 3u) << status.out;
  EXPECT_EQ(s["workers"][1]["name"], "inference");
  EXPECT_EQ(s["workers"][1]["origin"], "remote");
  EXPECT_EQ(s["workers"][1]["pid"], inference_->pid());
  const auto r = graspctl("client", request_args(30));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "ok") << r.out;
}

// A named service is a partition (docs/deploy.md "Several daemons on one domain"): credentials made
// with --services grant it, and only it, so a valid client is served there and refused elsewhere.
TEST_F(Security, ANamedServiceIsServedWhereThePermissionsGrantItsPartitionOnly) {
  start(185, "robot-a");
  const auto r = graspctl("client", request_args(30));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "ok") << r.out;
  for (const std::string other : {"--service robot-b", "--service ''"}) {
    const auto refused = graspctl("client", "status --timeout 5 " + other);
    EXPECT_NE(refused.exit_code, 0) << other << ": " << refused.out;
    EXPECT_NE(refused.err.find("Not Allowed By Security"), std::string::npos) << other << ": " << refused.err;
  }
  EXPECT_EQ(requests_received(), 1u);
}

}  // namespace
}  // namespace graspd::integration
