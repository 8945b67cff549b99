// Physics grasp trials (Simbody + FCL pre-checks) on a hand-made scene: one 5 x 5 x 10 cm box.
#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "box_scene.hpp"
#include "graspd/sim/grasp_trial.hpp"

namespace graspd::sim {
namespace {

using testing::kBoxHeight;
using testing::kBoxSide;
using testing::one_box_scene;

Eigen::Vector3d box_centre(const TabletopScene& scene) {
  return scene.objects.front().T_world_object.translation().cast<double>();
}

/// A grasp frame from its closing axis x and approach axis z (y = z x x) and the TCP.
Eigen::Isometry3d grasp(const Eigen::Vector3d& x, const Eigen::Vector3d& z, const Eigen::Vector3d& tcp) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x.normalized();
  T.linear().col(2) = z.normalized();
  T.linear().col(1) = T.linear().col(2).cross(T.linear().col(0));
  T.translation() = tcp;
  return T;
}

/// Top-down, closing across the 5 cm faces, TCP 2.5 cm below the box top.
Eigen::Isometry3d top_down_grasp(const TabletopScene& scene, const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  const Eigen::Vector3d tcp = box_centre(scene) + Eigen::Vector3d(0, 0, 0.5 * kBoxHeight - 0.025) + offset;
  return grasp(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), tcp);
}

TEST(GraspTrial, OutcomeNamesMatchTheThesis) {
  EXPECT_STREQ(to_string(TrialOutcome::Success), "success");
  EXPECT_STREQ(to_string(TrialOutcome::ApproachCollides), "approach collides");
  EXPECT_STREQ(to_string(TrialOutcome::FailedToGrasp), "failed to grasp");
  EXPECT_STREQ(to_string(TrialOutcome::GraspedFurniture), "grasped furniture");
  EXPECT_STREQ(to_string(TrialOutcome::RetreatCollides), "retreat collides");
  EXPECT_STREQ(to_string(TrialOutcome::Overrun), "trial overrun");
  EXPECT_STREQ(to_string(TrialOutcome::Unreachable), "unreachable");
  EXPECT_STREQ(to_string(TrialOutcome::ArmCollides), "arm collides");
}

TEST(GraspTrial, ConfigValidation) {
  EXPECT_TRUE(TrialConfig{}.validate());
  // The default configuration with one field changed.
  const auto with = [](auto change) {
    TrialConfig c;
    change(c);
    return c;
  };
  EXPECT_FALSE(with([](TrialConfig& c) { c.max_step = 0; }).validate());
  EXPECT_FALSE(with([](TrialConfig& c) { c.dynamic_friction = c.static_friction + 0.1; }).validate());
  EXPECT_FALSE(with([](TrialConfig& c) { c.max_steps = 0; }).validate());
  EXPECT_FALSE(with([](TrialConfig& c) { c.max_realizations = 0; }).validate());
  EXPECT_FALSE(with([](TrialConfig& c) { c.max_wall_time_s = -1; }).validate());
  EXPECT_FALSE(with([](TrialConfig& c) { c.finger_contact_spacing = 0; }).validate());
  EXPECT_FALSE(with([](TrialConfig& c) { c.free_object_margin = -0.01; }).validate());
  TrialConfig c = with([](TrialConfig& t) { t.contact_thickness = 0; });
  EXPECT_FALSE(c.validate());
  c.contact_thickness = 0.01;
  EXPECT_THROW(run_grasp_trial(one_box_scene(), top_down_grasp(one_box_scene()), 0.05, GripperConfig{},
                               [] { TrialConfig bad; bad.approach_speed = -1; return bad; }()),
               std::invalid_argument);
}

// A trial has a bounded cost: past its step budget it stops and says so instead of running on.
TEST(GraspTrial, TrialOverItsStepBudgetEndsAsOverrun) {
  const TabletopScene scene = one_box_scene();
  TrialConfig config;
  config.max_steps = 50;  // the centred grasp needs a few hundred
  const TrialResult r = run_grasp_trial(scene, top_down_grasp(scene), 0.05, GripperConfig{}, config);
  EXPECT_EQ(r.outcome, TrialOutcome::Overrun) << r.detail;
  EXPECT_EQ(r.object_id, -1) << r.detail;
  EXPECT_NE(r.detail.find("budget"), std::string::npos) << r.detail;
  // Checked every 10 ms simulated and at most max_steps / 10 steps apart: it stops soon after.
  EXPECT_GE(r.integrator_steps, 50) << r.detail;
  EXPECT_LE(r.integrator_steps, 50 + 5) << r.detail;
  EXPECT_LT(r.sim_time_s, 1.0) << r.detail;  // before the lift (approach 0.5 s, close <= 0.5 s)
}

// The same bound on the integrator's real unit of work, force evaluations: a stick-slip grip
// can need ~20 of them per step.
TEST(GraspTrial, TrialOverItsRealizationBudgetEndsAsOverrun) {
  const TabletopScene scene = one_box_scene();
  TrialConfig config;
  config.max_realizations = 300;  // the centred grasp needs a few thousand
  const TrialResult r = run_grasp_trial(scene, top_down_grasp(scene), 0.05, GripperConfig{}, config);
  EXPECT_EQ(r.outcome, TrialOutcome::Overrun) << r.detail;
  EXPECT_NE(r.detail.find("300 realizations"), std::string::npos) << r.detail;
  EXPECT_LT(r.integrator_steps, TrialConfig{}.max_steps / 10) << r.detail;
}

// Physics starts shortly before the open gripper first touches something on its approach: late
// for the centred grasp (the fingers pass beside the box), early for a finger that lands on the
// box top 3.5 cm before the grasp pose (and jams there, as it did on the whole approach).
TEST(GraspTrial, ApproachIsSimulatedFromShortlyBeforeTheFirstTouch) {
  const TabletopScene scene = one_box_scene();
  const TrialResult centred = run_grasp_trial(scene, top_down_grasp(scene), 0.05, GripperConfig{}, TrialConfig{});
  ASSERT_EQ(centred.outcome, TrialOutcome::Success) << centred.detail;
  const double t_approach = GripperConfig{}.pregrasp_offset / TrialConfig{}.approach_speed;
  EXPECT_GT(centred.sim_start_s, 0.6 * t_approach) << centred.detail;
  EXPECT_LT(centred.sim_start_s, t_approach) << centred.detail;
  const TrialResult landing = run_grasp_trial(scene, top_down_grasp(scene, Eigen::Vector3d(0.06, 0, 0)), 0.05,
                                              GripperConfig{}, TrialConfig{});
  EXPECT_EQ(landing.outcome, TrialOutcome::ApproachCollides) << landing.detail;
  EXPECT_NE(landing.detail.find("jammed"), std::string::npos) << landing.detail;
  EXPECT_LT(landing.sim_start_s, centred.sim_start_s - 0.05) << landing.detail;
}

TEST(GraspTrial, DefaultBudgetDecidesTheBoxTrial) {
  const TabletopScene scene = one_box_scene();
  const TrialResult r = run_grasp_trial(scene, top_down_grasp(scene), 0.05, GripperConfig{}, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::Success) << r.detail;
  EXPECT_GT(r.integrator_steps, 0) << r.detail;
  EXPECT_LT(r.integrator_steps, TrialConfig{}.max_steps) << r.detail;
  // Every step evaluates the forces at least once; the detail reports the same count.
  EXPECT_GT(r.force_evaluations, r.integrator_steps) << r.detail;
  EXPECT_LT(r.force_evaluations, TrialConfig{}.max_realizations) << r.detail;
  EXPECT_NE(r.detail.find(std::to_string(r.force_evaluations) + " realizations"), std::string::npos) << r.detail;
  // Approach 0.5 s, close until the fingers stall (at least 0.1 s, at most 0.5 s), lift 0.5 s,
  // hold 0.3 s: the fingers stop on the box well before close_time is over.
  EXPECT_GT(r.sim_time_s, 1.4) << r.detail;
  EXPECT_LT(r.sim_time_s, 1.7) << r.detail;
}

TEST(GraspTrial, CentredTopDownGraspLiftsTheBox) {
  const TabletopScene scene = one_box_scene();
  const GripperConfig gripper;
  const TrialResult r = run_grasp_trial(scene, top_down_grasp(scene), 0.05, gripper, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::Success) << r.detail;
  EXPECT_EQ(r.object_id, 2) << r.detail;
  EXPECT_NEAR(r.final_width, kBoxSide, 0.003) << r.detail;
  EXPECT_GT(r.final_width, gripper.min_closed_width);
  EXPECT_GT(r.wall_time_s, 0);
  RecordProperty("wall_time_s", std::to_string(r.wall_time_s));
  std::printf("centred grasp: %s, %s, %.3f s\n", to_string(r.outcome), r.detail.c_str(), r.wall_time_s);
}

// A parallel jaw turned 180 deg about its approach is the same grasp: the fingers trade contacts.
TEST(GraspTrial, TheGripperTurnedHalfAboutItsApproachHoldsTheSameGrasp) {
  const TabletopScene scene = one_box_scene();
  const Eigen::Isometry3d flipped = top_down_grasp(scene) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ());
  const TrialResult r = run_grasp_trial(scene, flipped, 0.05, GripperConfig{}, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::Success) << r.detail;
  EXPECT_EQ(r.object_id, 2) << r.detail;
  EXPECT_NEAR(r.final_width, kBoxSide, 0.003) << r.detail;
}

// A box too slippery to hold slides out of the grip as the gripper rises: once the fingers have
// closed fully the outcome is decided, and the simulation ends there instead of lifting and
// holding nothing to the end.
TEST(GraspTrial, FingersClosingFullyDuringTheLiftEndTheTrial) {
  const TabletopScene held = one_box_scene();
  TabletopScene slippery = held;
  slippery.objects.front().friction = 0.05;  // 2 x 0.05 x 5 N of grip against 2 N of weight
  const GripperConfig gripper;
  const TrialResult lifted = run_grasp_trial(held, top_down_grasp(held), 0.05, gripper, TrialConfig{});
  ASSERT_EQ(lifted.outcome, TrialOutcome::Success) << lifted.detail;
  const TrialResult r = run_grasp_trial(slippery, top_down_grasp(slippery), 0.05, gripper, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::FailedToGrasp) << r.detail;
  EXPECT_NE(r.detail.find("closed fully during the lift"), std::string::npos) << r.detail;
  EXPECT_LE(r.final_width, gripper.min_closed_width) << r.detail;
  // The fingers pass the box top 2.5 cm into the 7 cm lift; the held box goes on to the end of
  // the lift and the 0.3 s hold.
  EXPECT_LT(r.sim_time_s, lifted.sim_time_s - 0.2) << r.detail;
}

TEST(GraspTrial, GraspBesideTheBoxClosesOnNothing) {
  const TabletopScene scene = one_box_scene();
  const GripperConfig gripper;
  const TrialResult r =
      run_grasp_trial(scene, top_down_grasp(scene, Eigen::Vector3d(0, 0.10, 0)), 0.05, gripper, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::FailedToGrasp) << r.detail;
  EXPECT_EQ(r.object_id, -1);
  EXPECT_LE(r.final_width, gripper.min_closed_width) << r.detail;
}

TEST(GraspTrial, ApproachFromBelowThroughTheTableCollides) {
  const TabletopScene scene = one_box_scene();
  const Eigen::Vector3d tcp = box_centre(scene) + Eigen::Vector3d(0.15, 0, 0);
  const Eigen::Isometry3d T = grasp(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(),
                                    Eigen::Vector3d(tcp.x(), tcp.y(), scene.table_height + 0.01));
  const TrialResult r = run_grasp_trial(scene, T, 0.05, GripperConfig{}, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::ApproachCollides) << r.detail;
  EXPECT_EQ(r.object_id, -1);
  EXPECT_EQ(r.force_evaluations, 0) << r.detail;  // decided by the pre-checks: nothing simulated
}

TEST(GraspTrial, ApproachSweepThroughTheTableCollides) {
  // A top-down grasp away from the box with the TCP 5 mm above the table: the pre-grasp pose is
  // clear, but the fingertips reach 1 cm past the TCP, into the table, 5 mm before the sweep
  // ends. The detail names the gripper's part that touches first (palm, near finger, far finger
  // in turn).
  const TabletopScene scene = one_box_scene();
  const Eigen::Vector3d tcp(box_centre(scene).x() + 0.2, 0, scene.table_height + 0.005);
  const Eigen::Isometry3d T = grasp(Eigen::Vector3d::UnitY(), Eigen::Vector3d(0, 0, -1), tcp);
  const TrialResult r = run_grasp_trial(scene, T, 0.05, GripperConfig{}, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::ApproachCollides) << r.detail;
  EXPECT_NE(r.detail.find("approach hits the table (near finger) 5.0 mm before the grasp"), std::string::npos)
      << r.detail;
}

TEST(GraspTrial, PalmLandingOnTheBoxJamsTheApproach) {
  // TCP 5 cm below the top: the palm (behind the 4 cm of finger behind the TCP) would have to go
  // 1 cm into the box; the pre-checks pass (they only sweep against the table), the physics jams.
  const TabletopScene scene = one_box_scene();
  const TrialResult r =
      run_grasp_trial(scene, top_down_grasp(scene, Eigen::Vector3d(0, 0, -0.025)), 0.05, GripperConfig{}, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::ApproachCollides) << r.detail;
  EXPECT_NE(r.detail.find("jammed"), std::string::npos) << r.detail;
}

TEST(GraspTrial, BlockedRetreatCollides) {
  // A side grasp (approach along world +x, closing along world y) so that the pre-grasp pose is
  // beside the box, and a slab 3 cm above the box top, right where the lifted gripper would be.
  TabletopScene scene = one_box_scene();
  const Eigen::Vector3d c = box_centre(scene);
  const Eigen::Isometry3d T = grasp(Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), c + Eigen::Vector3d(0, 0, 0.01));
  SceneObject slab;
  slab.shape = "box";
  slab.mesh = make_box({0.15f, 0.15f, 0.02f});
  slab.T_world_object.translation() = (c + Eigen::Vector3d(0, 0, 0.5 * kBoxHeight + 0.03)).cast<float>();
  slab.id = 3;
  scene.objects.push_back(slab);
  const TrialResult r = run_grasp_trial(scene, T, 0.05, GripperConfig{}, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::RetreatCollides) << r.detail;
  EXPECT_NE(r.detail.find("box 3"), std::string::npos) << r.detail;
}

// Domestic scenes: furniture parts are real obstacles (hand-made shelf: two boards 13 cm apart).
constexpr double kLowerBoard = 0.5, kBoardGap = 0.13, kBoard = 0.02;

DomesticScene shelf_with_box() {
  DomesticScene scene;
  scene.furniture.kind = "shelf";
  for (const double top : {kLowerBoard, kLowerBoard + kBoardGap}) {
    Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
    T.translation() = Eigen::Vector3f(0.0f, 0.0f, static_cast<float>(top - 0.5 * kBoard));
    scene.furniture.parts.push_back(make_box({0.8f, 0.4f, static_cast<float>(kBoard)}).transformed(T));
  }
  SupportSurface lower{{0, 0, kLowerBoard}, {0.76, 0.36}, 0};
  lower.clearance = kBoardGap - kBoard;
  scene.furniture.supports = {lower, {{0, 0, kLowerBoard + kBoardGap}, {0.76, 0.36}, 0}};
  SceneObject box;
  box.shape = "box";
  box.mesh = make_box({kBoxSide, kBoxSide, 0.08f});
  box.T_world_object.translation() = Eigen::Vector3f(0.0f, 0.0f, static_cast<float>(kLowerBoard) + 0.04f);
  box.id = 2;
  scene.objects.push_back(box);
  scene.support_of.push_back(0);
  return scene;
}

TEST(DomesticTrial, SideGraspLiftsTheBoxOffItsShelfBoard) {
  // Approach from the front (along world +y), closing along world x, TCP 3 cm above the board:
  // with a 4 cm lift the palm (5 cm tall) stays below the board above.
  const DomesticScene scene = shelf_with_box();
  const Eigen::Isometry3d T =
      grasp(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d(0, 0.0, kLowerBoard + 0.03));
  GripperConfig gripper;
  gripper.lift_height = 0.04;
  const TrialResult r = run_grasp_trial(scene, T, 0.05, gripper, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::Success) << r.detail;
  EXPECT_EQ(r.object_id, 2) << r.detail;
}

TEST(DomesticTrial, TheBoardAboveBlocksTopDownGraspsAndTheLift) {
  const DomesticScene scene = shelf_with_box();
  // Top-down: the pre-grasp pose 10 cm above the TCP is inside the board above.
  const Eigen::Isometry3d top = grasp(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(),
                                      Eigen::Vector3d(0, 0, kLowerBoard + 0.06));
  const TrialResult a = run_grasp_trial(scene, top, 0.05, GripperConfig{}, TrialConfig{});
  EXPECT_EQ(a.outcome, TrialOutcome::ApproachCollides) << a.detail;
  EXPECT_NE(a.detail.find("the shelf"), std::string::npos) << a.detail;
  // From the front with the thesis's 7 cm lift: the lifted palm reaches into the board above.
  const Eigen::Isometry3d side =
      grasp(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d(0, 0, kLowerBoard + 0.05));
  const TrialResult b = run_grasp_trial(scene, side, 0.05, GripperConfig{}, TrialConfig{});
  EXPECT_EQ(b.outcome, TrialOutcome::RetreatCollides) << b.detail;
}

TEST(DomesticTrial, FingersAroundTheBoardEdgeGraspFurniture) {
  // Closing vertically across the front edge of the lower board, approaching from the front.
  const DomesticScene scene = shelf_with_box();
  const Eigen::Isometry3d T = grasp(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                    Eigen::Vector3d(0.25, -0.2 + 0.02, kLowerBoard - 0.5 * kBoard));
  const TrialResult r = run_grasp_trial(scene, T, 0.03, GripperConfig{}, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::GraspedFurniture) << r.detail;
}

}  // namespace
}  // namespace graspd::sim
