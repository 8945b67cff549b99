#pragma once
/// @file
/// The inference worker: prepared frames in, grasp candidates (both frames) out.

#include <memory>

#include "graspd/common/dds.hpp"
#include "graspd/config/config.hpp"

namespace graspd::inference {

class InferenceNode {
 public:
  InferenceNode(dds::Participant& participant, const Config& config);
  ~InferenceNode();
  /// Serves until shutdown_requested().
  void run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::inference
