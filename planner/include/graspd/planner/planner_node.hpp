#pragma once
/// @file
/// The planner worker: joins each request's candidates with its collision map, checks and ranks
/// the grasps, and publishes the request's result (arm planning with OMPL arrives later, here).

#include <memory>

#include "graspd/common/dds.hpp"
#include "graspd/config/config.hpp"

namespace graspd::planner {

class PlannerNode {
 public:
  PlannerNode(dds::Participant& participant, const Config& config);
  ~PlannerNode();
  /// Serves until shutdown_requested().
  void run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::planner
