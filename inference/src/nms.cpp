#include "graspd/inference/nms.hpp"

#include <algorithm>

namespace graspd::inference {

std::vector<GraspProposal> suppress_non_maxima(std::vector<GraspProposal> proposals, const NmsConfig& config) {
  std::stable_sort(proposals.begin(), proposals.end(),
                   [](const GraspProposal& a, const GraspProposal& b) { return a.confidence > b.confidence; });
  std::vector<GraspProposal> kept;
  const double d2 = config.min_distance_px * config.min_distance_px;
  for (const auto& p : proposals) {
    if (p.confidence < config.threshold) break;
    const bool suppressed = std::any_of(kept.begin(), kept.end(), [&](const GraspProposal& k) {
      const double du = k.u - p.u, dv = k.v - p.v;
      return du * du + dv * dv < d2;
    });
    if (suppressed) continue;
    kept.push_back(p);
    if (static_cast<int>(kept.size()) >= config.max_proposals) break;
  }
  return kept;
}

}  // namespace graspd::inference
