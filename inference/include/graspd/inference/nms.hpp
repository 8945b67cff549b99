#pragma once
/// @file
/// Non-maximum suppression of grasp proposals in pixel space (thesis §5.3).

#include <vector>

#include "graspd/common/grasp.hpp"
#include "graspd/inference/config.hpp"

namespace graspd::inference {

/// Keeps proposals with confidence >= threshold, best first, none closer than min_distance_px to a
/// better kept one, at most max_proposals.
std::vector<GraspProposal> suppress_non_maxima(std::vector<GraspProposal> proposals, const NmsConfig& config);

}  // namespace graspd::inference
