#pragma once
/// @file
/// The floor of every benchmark: a random visible pixel as the contact, a random orientation and
/// a random width. Physics must fail it almost always; a benchmark that does not is broken.

#include <random>

#include "graspd/inference/proposer.hpp"

namespace graspd::inference {

class RandomProposer final : public Proposer {
 public:
  RandomProposer(const InferenceConfig& inference, const GripperConfig& gripper);
  std::vector<GraspProposal> propose(const DepthInput& input) override;
  std::string name() const override { return "random"; }

 private:
  InferenceConfig config_;
  GripperConfig gripper_;
  std::mt19937_64 rng_;
};

}  // namespace graspd::inference
