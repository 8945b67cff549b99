// Non-maximum suppression in pixel space (thesis §5.3).
#include <gtest/gtest.h>

#include "graspd/inference/nms.hpp"

namespace graspd::inference {
namespace {

GraspProposal at(int u, int v, double confidence) {
  GraspProposal g;
  g.u = u;
  g.v = v;
  g.confidence = confidence;
  return g;
}

TEST(Nms, KeepsTheBestOfNeighboursAboveTheThresholdBestFirst) {
  NmsConfig config;  // 4 px, 0.29, 10
  const auto kept = suppress_non_maxima({at(10, 10, 0.5), at(12, 10, 0.9), at(30, 30, 0.7), at(50, 50, 0.2)}, config);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].u, 12);  // 0.9 suppresses its neighbour at 2 px
  EXPECT_EQ(kept[1].u, 30);  // 0.2 is below the threshold
}

TEST(Nms, StopsAtMaxProposals) {
  NmsConfig config;
  config.max_proposals = 3;
  std::vector<GraspProposal> many;
  for (int i = 0; i < 20; ++i) many.push_back(at(10 * i, 0, 0.3 + 0.01 * i));
  const auto kept = suppress_non_maxima(many, config);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_DOUBLE_EQ(kept[0].confidence, 0.3 + 0.19);
}

TEST(Nms, DistanceExactlyAtTheMinimumIsKept) {
  NmsConfig config;
  const auto kept = suppress_non_maxima({at(0, 0, 0.9), at(4, 0, 0.8)}, config);
  EXPECT_EQ(kept.size(), 2u);
}

}  // namespace
}  // namespace graspd::inference
