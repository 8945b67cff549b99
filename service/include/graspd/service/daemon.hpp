#pragma once
/// @file
/// graspd, the daemon: owns the public topics, supervises the three workers (spawn, heartbeat
/// watch, restart with back-off) and answers every request exactly once.

#include <memory>
#include <string>
#include <vector>

#include "graspd/common/config.hpp"
#include "graspd/common/dds.hpp"

namespace graspd::service {

/// How the daemon starts its workers.
struct WorkerLaunch {
  std::string directory;    ///< where graspd-perception, -inference, -planner are
  std::string config_file;  ///< passed on as --config (empty = none)
  uint32_t domain_id = 0;
  std::string service;      ///< passed on as --service (empty = the unnamed service)
  std::string log_level = "info";

  /// "domain 7" or "domain 7, service robot-a", for messages.
  std::string where() const;
  /// The options that put a worker where the daemon is: --domain, and --service when it has one.
  std::vector<std::string> place_args() const;
};

class Daemon {
 public:
  Daemon(dds::Participant& participant, const Config& config, WorkerLaunch launch);
  ~Daemon();
  /// Serves until shutdown_requested(); then stops the workers and answers what is in flight.
  void run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::service
