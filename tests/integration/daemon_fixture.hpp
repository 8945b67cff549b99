#pragma once
// Starts the real graspd (which starts its real workers) on a private DDS domain, and a real
// client on the same domain. Every test uses its own domain so tests can run in parallel.

#include <chrono>
#include <csignal>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "graspd/client/client.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/service/child_process.hpp"
#include "graspd/testing/eventually.hpp"

namespace graspd::integration {

inline std::string bin_dir() { return GRASPD_BIN_DIR; }

using graspd::testing::eventually;  // polls every 20 ms, 30 s unless told

class DaemonTest : public ::testing::Test {
 protected:
  /// Starts graspd on `domain` and waits until it reports ready (the status's `ready`: every
  /// worker heard from and connected; never a sleep).
  /// `graspd`: the daemon's executable (default: this build's). `service`: graspd --service, and
  /// the client's service ("" = the unnamed one).
  void start(uint32_t domain, const std::vector<std::string>& extra_args = {}, const std::string& graspd = "",
             const std::string& service = "") {
    launch(domain, extra_args, graspd, service);
    auto ready = client_->wait_ready(std::chrono::seconds(30));
    ASSERT_TRUE(ready) << ready.error();
  }

  /// Starts graspd on `domain` and a client, without waiting for anything.
  void launch(uint32_t domain, const std::vector<std::string>& extra_args = {}, const std::string& graspd = "",
              const std::string& service = "") {
    domain_ = domain;
    std::vector<std::string> args = place_args(domain, service);
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    daemon_ = std::make_unique<service::ChildProcess>(graspd.empty() ? bin_dir() + "/graspd" : graspd, args);
    client_ = std::make_unique<client::Client>(domain, "", service);
  }

  void TearDown() override {
    client_.reset();
    if (daemon_) daemon_->stop(std::chrono::milliseconds(5000));
  }

  /// The pid of a worker as the status reports it (0 when not found).
  int worker_pid(const std::string& name) {
    auto s = client_->status(std::chrono::seconds(5));
    if (!s) return 0;
    for (const auto& w : s->workers)
      if (w.name == name) return w.pid;
    return 0;
  }

  client::Client& client() { return *client_; }
  service::ChildProcess& daemon() { return *daemon_; }
  uint32_t domain() const { return domain_; }

 private:
  uint32_t domain_ = 0;
  std::unique_ptr<service::ChildProcess> daemon_;
  std::unique_ptr<client::Client> client_;
};

}  // namespace graspd::integration
