// The arm executing what the planner planned: a box on a table in front of the robot,
// seen by the robot's head camera; the service's pipeline (bench/pipeline.hpp) with arm planning
// proposes and plans; the Simbody arm (sim/arm_executor.hpp) follows the plan in physics. The
// analytic proposer proposes, so that what is tested is the arm's execution of a grasp square to
// the box's faces, not which grasp a trained network ranks first (the shipped GP-net+'s best from
// this view closes across the box's diagonal).
#include <cmath>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "../sim/box_scene.hpp"
#include "graspd/bench/pipeline.hpp"
#include "graspd/formats/files.hpp"
#include "graspd/kinematics/robot_geometry.hpp"
#include "graspd/planner/arm_planner.hpp"
#include "graspd/sim/arm_executor.hpp"
#include "graspd/sim/depth_camera.hpp"

namespace graspd::bench {
namespace {

using sim::testing::one_box_scene;

kinematics::RobotDescription shipped_robot() {
  auto robot = kinematics::load_robot(kinematics::default_robot_path());
  if (!robot) throw std::runtime_error(robot.error());
  return *robot;
}

/// The scene, the robot standing at the table, what its head camera saw and what graspd answered.
struct Planned {
  sim::TabletopScene scene = one_box_scene();
  sim::ArmExecutor executor = *sim::ArmExecutor::create(shipped_robot(), GripperConfig{});
  Eigen::Isometry3d T_world_base = sim::robot_base_pose(scene, 0.27);
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  std::optional<PipelineAnswer> answer;

  Planned() {
    const Eigen::Vector3d box = scene.objects.front().T_world_object.translation().cast<double>();
    T_world_camera = executor.camera_pose(T_world_base, box);
    const sim::DepthImage image = scene.ray_cast_scene().render(sim::thesis_camera(), T_world_camera);
    formats::DepthRequest request;
    request.depth = formats::depth_to_millimetres(image.depth);
    request.camera = formats::camera_info(sim::thesis_camera(), T_world_base.inverse() * T_world_camera);
    Config config;
    config.inference.proposer = "analytic";
    config.planner.arm.enabled = true;
    // Budgets for a loaded test machine: the figures are graspd-bench arm's.
    config.planner.arm.time_budget_s = 10;
    config.planner.arm.grasp_time_budget_s = 5;
    Pipeline pipeline(config);
    auto a = pipeline.answer(request);
    if (!a) throw std::runtime_error(a.error());
    answer = std::move(*a);
  }

  /// The first (best reachable) grasp's command with its planned motion.
  sim::ArmMotion motion() const {
    const planner::ArmPlan& plan = *answer->arm.front();
    return {T_world_base, plan.to_pregrasp, plan.approach, plan.lift};
  }
  sim::GraspCommand command(const sim::ArmMotion* arm) const {
    const GraspProposal& g = answer->grasps.front();
    return {T_world_base * g.T_base_grasp, g.width, arm};
  }
};

const Planned& planned() {
  static const Planned p;
  return p;
}

TEST(ArmExecution, TheHeadCameraLooksAtItsTarget) {
  const Planned& p = planned();
  const Eigen::Vector3d target = p.scene.objects.front().T_world_object.translation().cast<double>();
  const Eigen::Vector3d to_target = (target - p.T_world_camera.translation()).normalized();
  EXPECT_GT(p.T_world_camera.linear().col(2).dot(to_target), std::cos(M_PI / 180));
  EXPECT_GT(p.T_world_camera.translation().z(), p.scene.table_height + 0.2);  // the head, above the table
}

TEST(ArmExecution, ExecutingThePlannedTrajectoryLiftsTheBox) {
  const Planned& p = planned();
  ASSERT_GT(p.answer->reachable, 0u) << p.answer->grasps.size() << " grasps, none reachable";
  const sim::ArmMotion motion = p.motion();
  const sim::TrialResult r = p.executor.execute(p.scene, p.command(&motion));
  EXPECT_EQ(r.outcome, sim::TrialOutcome::Success) << r.detail;
  EXPECT_EQ(r.object_id, 2) << r.detail;
}

TEST(ArmExecution, AGraspWithoutAMotionIsUnreachable) {
  const Planned& p = planned();
  ASSERT_FALSE(p.answer->grasps.empty());
  const sim::TrialResult r = p.executor.execute(p.scene, p.command(nullptr));
  EXPECT_EQ(r.outcome, sim::TrialOutcome::Unreachable) << r.detail;
}

// The robot standing 10 cm away from where it was planned: the motion no longer leads to the grasp.
TEST(ArmExecution, AMotionThatMissesTheGraspIsUnreachable) {
  const Planned& p = planned();
  ASSERT_GT(p.answer->reachable, 0u);
  sim::ArmMotion motion = p.motion();
  motion.T_world_base.translation().x() -= 0.1;
  const sim::TrialResult r = p.executor.execute(p.scene, p.command(&motion));
  EXPECT_EQ(r.outcome, sim::TrialOutcome::Unreachable) << r.detail;
  EXPECT_NE(r.detail.find("mm and"), std::string::npos) << r.detail;
}

// A parallel jaw turned 180 deg about its approach holds the same grasp: the arm's motion to the
// best grasp, planned flipped against the frame's map, ends at the grasp turned so, and the robot
// executes it (the trial itself is the same grasp's: GraspTrial.TheGripperTurnedHalf...).
TEST(ArmExecution, AGraspTheArmTakesFlippedIsExecuted) {
  const Planned& p = planned();
  ASSERT_GT(p.answer->reachable, 0u);
  const auto geometry = kinematics::RobotGeometry::load(shipped_robot());
  ASSERT_TRUE(geometry) << geometry.error();
  const auto allowed = geometry->compute_allowed_collisions(2000, 1);
  const planner::ArmCollisionWorld world(*geometry, allowed, *p.answer->map, PlannerConfig{}.collision_margin);
  planner::ArmPlannerOptions options;
  options.time_budget_s = 5;
  planner::ArmPlanner arm(shipped_robot(), GripperConfig{}, options);
  const bool was_flipped = !p.answer->choices.empty() && p.answer->choices.front().flipped;
  const planner::ArmPlan plan =
      arm.plan(world, shipped_robot().home, p.answer->grasps.front(), 0, planner::ArmTake{!was_flipped});
  ASSERT_TRUE(plan.planned()) << plan.reason;
  const sim::ArmMotion motion{p.T_world_base, plan.to_pregrasp, plan.approach, plan.lift};
  const sim::TrialResult r = p.executor.execute(p.scene, p.command(&motion));
  // Executed to the grasp, the fingers closed there. (Whether the grasp survives the lift depends
  // on how fast the arm arrives, and the flipped wrist arrives otherwise: the trial is not asked
  // here.)
  EXPECT_TRUE(r.outcome == sim::TrialOutcome::Success || r.outcome == sim::TrialOutcome::FailedToGrasp)
      << sim::to_string(r.outcome) << ": " << r.detail;
}

// An object the camera never saw, where the forearm passes halfway to the pre-grasp posture: the
// planner could not avoid it, the executed motion runs into it.
TEST(ArmExecution, AnUnseenObjectOnTheWayIsHitByTheArm) {
  const Planned& p = planned();
  ASSERT_GT(p.answer->reachable, 0u);
  const sim::ArmMotion motion = p.motion();
  const auto geometry = kinematics::RobotGeometry::load(shipped_robot());
  ASSERT_TRUE(geometry) << geometry.error();
  const auto& links = geometry->links();
  const size_t forearm = static_cast<size_t>(std::find(links.begin(), links.end(), "arm_4_link") - links.begin());
  ASSERT_LT(forearm, links.size());
  const Eigen::VectorXd q = motion.to_pregrasp.position_at(0.5 * motion.to_pregrasp.duration());
  const Eigen::Isometry3d T_base_shape =
      geometry->link_poses(q)[forearm] * geometry->shapes(forearm).front().T_link_shape;
  const Eigen::Vector3d at = motion.T_world_base * T_base_shape.translation();
  sim::TabletopScene scene = p.scene;
  sim::SceneObject block;
  block.shape = "block";
  block.mesh = sim::make_box({0.04f, 0.04f, 0.04f});
  block.T_world_object.translation() = at.cast<float>();
  block.id = 3;
  scene.objects.push_back(block);
  const sim::TrialResult r = p.executor.execute(scene, p.command(&motion));
  EXPECT_EQ(r.outcome, sim::TrialOutcome::ArmCollides) << r.detail;
  EXPECT_NE(r.detail.find("arm_4_link hits block 3"), std::string::npos) << r.detail;
  EXPECT_NE(r.detail.find("on the way to the pre-grasp pose"), std::string::npos) << r.detail;
}

}  // namespace
}  // namespace graspd::bench
