// Non-maximum suppression in pixel space (thesis §5.3).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

// The random proposer lives here too: it shares the proposer plumbing and needs no scene.
#include "graspd/inference/random_proposer.hpp"

namespace graspd::inference {
namespace {

TEST(RandomProposer, ProposesOnVisiblePixelsWithValidGraspsDeterministically) {
  InferenceConfig config;
  config.proposer = "random";
  GripperConfig gripper;
  DepthInput in;
  in.depth = cv::Mat1f(48, 64, std::numeric_limits<float>::quiet_NaN());
  in.depth(cv::Rect(10, 10, 20, 20)).setTo(0.6f);
  in.camera.width = 64;
  in.camera.height = 48;
  in.camera.fx = in.camera.fy = 50;
  in.camera.cx = 32;
  in.camera.cy = 24;
  auto proposer = make_proposer(config, gripper);
  EXPECT_EQ(proposer->name(), "random");
  const auto a = proposer->propose(in);
  ASSERT_EQ(a.size(), static_cast<size_t>(config.nms.max_proposals));
  for (size_t i = 0; i < a.size(); ++i) {
    const auto& g = a[i];
    EXPECT_FALSE(std::isnan(in.depth(g.v, g.u)));
    EXPECT_NEAR(g.T_camera_grasp.linear().determinant(), 1.0, 1e-9);
    EXPECT_GE(g.width, 0.0);
    EXPECT_LE(g.width, gripper.max_opening);
    if (i > 0) {
      EXPECT_GE(a[i - 1].confidence, g.confidence);
    }
  }
  const auto b = make_proposer(config, gripper)->propose(in);
  EXPECT_EQ(a[0].u, b[0].u);
  EXPECT_TRUE(a[0].T_camera_grasp.isApprox(b[0].T_camera_grasp));
  EXPECT_TRUE(RandomProposer(config, gripper).propose(DepthInput{cv::Mat1f(48, 64, NAN), in.camera, {}}).empty());
}

}  // namespace
}  // namespace graspd::inference
