#pragma once
/// @file
/// The perception worker: DDS in (frames from the daemon), DDS out (prepared frames to inference,
/// collision maps to the planner, errors to the daemon). All algorithms live in this library.

#include <memory>

#include "graspd/common/dds.hpp"
#include "graspd/config/config.hpp"

namespace graspd::perception {

class PerceptionNode {
 public:
  PerceptionNode(dds::Participant& participant, const Config& config);
  ~PerceptionNode();
  /// Serves until shutdown_requested().
  void run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::perception
