// The in-process pipeline (bench/pipeline.hpp): the workers' stage code on frames exactly as a
// client sends them, with the default configuration. The service test
// Service.AnswersExactlyAsTheInProcessPipeline checks that graspd answers the same.
#include <cmath>

#include <gtest/gtest.h>

#include "graspd/bench/pipeline.hpp"
#include "graspd/testing/scenes.hpp"

namespace graspd::bench {
namespace {

/// Distance between the vertical axis through the base origin (the test cylinder's axis) and the
/// line through the grasp's visible contact along its closing axis.
double closing_line_to_axis(const GraspProposal& g) {
  const Eigen::Vector3d x = g.T_base_grasp.linear().col(0);
  const Eigen::Vector3d n = x.cross(Eigen::Vector3d::UnitZ());
  return std::abs(g.contact_base.dot(n.normalized()));
}

// A standing cylinder (r 3 cm, h 12 cm) seen from 0.7 m at 25 deg elevation: the visible half
// gives widths below the diameter. The gripper approaches open, so the planner keeps grasps
// through the axis (the model that put the far finger at the proposed width rejected all ten).
TEST(Pipeline, StandingCylinderSeenLowGetsAGraspThroughItsAxis) {
  testing::View view;
  view.distance = 0.7;
  view.phi = (90.0 - 25.0) * M_PI / 180.0;
  Pipeline pipeline{Config{}};
  const auto answer = pipeline.answer(testing::make_request(testing::named_scene("cylinder"), view));
  ASSERT_TRUE(answer) << answer.error();
  ASSERT_GT(answer->proposals, 0u);
  std::string why;
  for (const auto& [reason, n] : answer->rejected) why += " " + std::to_string(n) + " " + reason;
  ASSERT_GT(answer->clear, 0u) << answer->proposals << " proposals, every one rejected:" << why;
  const GraspProposal& best = answer->grasps.front();
  EXPECT_TRUE(best.collision_free);
  EXPECT_LT(closing_line_to_axis(best), 0.015);
}

// A box wider than the gripper opens (20 cm) cannot be grasped, from any side: neither proposer
// gets a grasp past the planner, the arm's turned orientations included.
TEST(Pipeline, BoxWiderThanTheGripperGetsNoGrasp) {
  for (const char* proposer : {"analytic", "gpnet"}) {
    for (const bool arm : {false, true}) {
      Config config;
      config.inference.proposer = proposer;
      config.planner.arm.enabled = arm;
      // The named scene stands at its base frame's origin, where the robot's body would be: the self
      // filter would cut it out of the map.
      config.planner.scene.self_filter = false;
      Pipeline pipeline{config};
      const auto answer = pipeline.answer(testing::make_request(testing::named_scene("wide-box"), {}));
      ASSERT_TRUE(answer) << answer.error();
      EXPECT_EQ(answer->clear, 0u) << proposer << (arm ? " with the arm" : "");
    }
  }
}

// Bad input is answered with the service's own message.
TEST(Pipeline, InvalidFrameIsAnsweredWithTheServicesMessage) {
  Pipeline pipeline{Config{}};
  auto request = testing::make_request(testing::named_scene("box"), {});
  request.camera.k[0] = -1;
  const auto answer = pipeline.answer(request);
  ASSERT_FALSE(answer);
  EXPECT_EQ(answer.error().rfind("invalid frame: ", 0), 0u) << answer.error();
}

}  // namespace
}  // namespace graspd::bench
