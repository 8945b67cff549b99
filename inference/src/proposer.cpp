#include "graspd/inference/proposer.hpp"

#include "graspd/inference/analytic_proposer.hpp"
#include "graspd/inference/gpnet_proposer.hpp"
#include "graspd/inference/random_proposer.hpp"

namespace graspd::inference {

std::unique_ptr<Proposer> make_proposer(const InferenceConfig& inference, const GripperConfig& gripper) {
  if (inference.proposer == "analytic") return std::make_unique<AnalyticProposer>(inference, gripper);
  if (inference.proposer == "random") return std::make_unique<RandomProposer>(inference, gripper);
  if (inference.proposer == "gpnet") return std::make_unique<GpnetProposer>(inference, gripper);
  throw ConfigError("unknown proposer '" + inference.proposer + "' (gpnet, analytic, random)");
}

}  // namespace graspd::inference
