#pragma once
/// @file
/// graspd, the daemon: owns the public topics, supervises the three workers (spawn, heartbeat
/// watch, restart with back-off) and answers every request exactly once.

#include <memory>
#include <string>
#include <vector>

#include "graspd/common/dds.hpp"
#include "graspd/config/config.hpp"
#include "graspd/service/supervisor.hpp"

namespace graspd::service {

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
