#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "arm_world.hpp"
#include "graspd/common/geometry.hpp"
#include "graspd/planner/arm_planner.hpp"
#include "graspd/planner/planner_stage.hpp"
#include "graspd/planner/scene_map.hpp"

namespace graspd::planner {
namespace {

/// A table 0.45-1.0 m in front of the robot, its top at 0.71 m, a 6 x 6 x 9 cm box on it.
octomap::OcTree table_with_box() {
  octomap::OcTree map(0.01);
  fill(map, Eigen::Vector3d(0.45, -0.45, 0.70), Eigen::Vector3d(1.0, 0.45, 0.71));
  fill(map, Eigen::Vector3d(0.60, -0.025, 0.72), Eigen::Vector3d(0.65, 0.025, 0.80));
  return map;
}

/// The box taken from above, the fingers closing along y.
GraspProposal top_grasp(const Eigen::Vector3d& tcp = Eigen::Vector3d(0.625, 0.0, 0.78)) {
  GraspProposal g;
  g.T_base_grasp.linear().col(0) = Eigen::Vector3d::UnitY();   // closing
  g.T_base_grasp.linear().col(1) = Eigen::Vector3d::UnitX();
  g.T_base_grasp.linear().col(2) = -Eigen::Vector3d::UnitZ();  // approach: down
  g.T_base_grasp.translation() = tcp;
  g.width = 0.06;
  return g;
}

ArmPlannerOptions generous() {
  ArmPlannerOptions o;
  o.time_budget_s = 3.0;  // the test asks whether a plan exists, not how fast (bench/ measures that)
  return o;
}

/// Checks a trajectory with the reference at every 2 mm any point of the robot moves.
void expect_touches_nothing(const ShippedRobot& r, const Reference& reference, const kinematics::JointTrajectory& t,
                            const std::vector<ArmCollisionWorld::Box>& ignore, const char* part) {
  ASSERT_FALSE(t.points.empty()) << part;
  for (size_t k = 0; k + 1 < t.points.size(); ++k) {
    const Eigen::VectorXd& a = t.points[k].position;
    const Eigen::VectorXd& b = t.points[k + 1].position;
    const int steps = reference_steps(r, a, b);
    for (int s = 0; s <= steps; ++s) {
      const Eigen::VectorXd q = a + (static_cast<double>(s) / steps) * (b - a);
      ASSERT_FALSE(reference.collides(q, ignore)) << part << " touches something at point " << k << " + " << s << "/"
                                                  << steps;
      ASSERT_TRUE(r.robot.chain.within_limits(q, 1e-9)) << part;
    }
  }
}

TEST(ArmPlanner, ABoxOnATableGetsATrajectoryThatTouchesNothing) {
  const ShippedRobot r = shipped();
  const octomap::OcTree map = table_with_box();
  const ArmCollisionWorld world(r.geometry, r.allowed, map, 0.002);
  const GripperConfig gripper;
  ArmPlanner planner(r.robot, gripper, generous());
  const GraspProposal grasp = top_grasp();
  const ArmPlan plan = planner.plan(world, r.robot.home, grasp);
  ASSERT_TRUE(plan.planned()) << to_string(plan.status) << ": " << plan.reason;
  EXPECT_TRUE(plan.reason.empty());
  EXPECT_GT(plan.planning_time_s, 0);

  // One motion, continuous from the start posture through the grasp to the lifted pose.
  const auto& chain = r.robot.chain;
  EXPECT_TRUE(plan.to_pregrasp.points.front().position.isApprox(r.robot.home));
  EXPECT_TRUE(plan.to_pregrasp.points.back().position.isApprox(plan.approach.points.front().position));
  EXPECT_TRUE(plan.approach.points.back().position.isApprox(plan.lift.points.front().position));
  EXPECT_EQ(plan.to_pregrasp.joint_names, chain.joint_names());
  // The approach ends at the grasp, starts at the pre-grasp pose 10 cm back along the approach; the
  // lift ends 7 cm above the grasp.
  const auto near = [](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return (a.translation() - b.translation()).norm() < 1e-4 && a.linear().isApprox(b.linear(), 1e-4);
  };
  EXPECT_TRUE(near(chain.forward(plan.approach.points.back().position), grasp.T_base_grasp));
  Eigen::Isometry3d pregrasp = grasp.T_base_grasp;
  pregrasp.translation() -= gripper.pregrasp_offset * grasp.T_base_grasp.linear().col(2);
  EXPECT_TRUE(near(chain.forward(plan.approach.points.front().position), pregrasp));
  Eigen::Isometry3d lifted = grasp.T_base_grasp;
  lifted.translation().z() += gripper.lift_height;
  EXPECT_TRUE(near(chain.forward(plan.lift.points.back().position), lifted));
  // Along the approach the gripper stays on the straight line.
  for (const auto& p : plan.approach.points) {
    const Eigen::Vector3d tcp = chain.forward(p.position).translation();
    EXPECT_LT(std::hypot(tcp.x() - grasp.T_base_grasp.translation().x(), tcp.y() - grasp.T_base_grasp.translation().y()),
              1e-3);
  }
  // Velocities within the URDF's limits.
  for (const auto* t : {&plan.to_pregrasp, &plan.approach, &plan.lift}) {
    for (const auto& p : t->points) {
      for (int j = 0; j < chain.dof(); ++j) {
        EXPECT_LE(std::abs(p.velocity[j]), chain.joints()[static_cast<size_t>(j)].max_velocity + 1e-9);
      }
    }
  }

  // Checked independently, at a finer step than the planner's (4 mm) against every voxel: the object
  // is an obstacle on the way to the pre-grasp pose, not between the fingers.
  const Reference reference(r, map, 0.0);
  const std::vector<ArmCollisionWorld::Box> object{planner.object_region(grasp, 0.01)};
  expect_touches_nothing(r, reference, plan.to_pregrasp, {}, "the way to the pre-grasp pose");
  expect_touches_nothing(r, reference, plan.approach, object, "the approach");
  expect_touches_nothing(r, reference, plan.lift, object, "the lift");
}

TEST(ArmPlanner, ABoxBehindAWallGetsNoPlanAndSaysWhy) {
  const ShippedRobot r = shipped();
  octomap::OcTree map = table_with_box();
  fill(map, Eigen::Vector3d(0.35, -0.8, 0.0), Eigen::Vector3d(0.36, 0.8, 1.6));  // floor to 1.6 m, 0.35 m ahead
  const ArmCollisionWorld world(r.geometry, r.allowed, map, 0.002);
  ArmPlanner planner(r.robot, GripperConfig{}, generous());
  const ArmPlan plan = planner.plan(world, r.robot.home, top_grasp());
  EXPECT_FALSE(plan.planned());
  EXPECT_NE(plan.status, ArmPlanStatus::OutOfReach) << "the box is within reach; the wall is in the way";
  EXPECT_NE(plan.reason.find("the map"), std::string::npos) << to_string(plan.status) << ": " << plan.reason;
  EXPECT_TRUE(plan.to_pregrasp.points.empty());
}

/// An axis-aligned block of a scene.
struct Block {
  Eigen::Vector3d lo, hi;
};

/// The points a camera at `camera` looking at `target` sees of `blocks`: a ray every `step` rad
/// within `half_angle` of its axis, each ending on the first block it meets (slab test).
std::vector<Eigen::Vector3f> scan(const Eigen::Vector3d& camera, const Eigen::Vector3d& target, double half_angle,
                                  const std::vector<Block>& blocks, double step = 0.004) {
  const Eigen::Vector3d axis = (target - camera).normalized();
  const Eigen::Vector3d side = axis.unitOrthogonal(), up = axis.cross(side);
  std::vector<Eigen::Vector3f> points;
  for (double a = -half_angle; a <= half_angle; a += step) {
    for (double b = -half_angle; b <= half_angle; b += step) {
      const Eigen::Vector3d d = (axis + std::tan(a) * side + std::tan(b) * up).normalized();
      double nearest = std::numeric_limits<double>::infinity();
      for (const Block& k : blocks) {
        double t0 = 0, t1 = nearest;
        for (int i = 0; i < 3 && t0 <= t1; ++i) {
          if (std::abs(d[i]) < 1e-12) {
            if (camera[i] < k.lo[i] || camera[i] > k.hi[i]) t0 = t1 + 1;
            continue;
          }
          double u = (k.lo[i] - camera[i]) / d[i], v = (k.hi[i] - camera[i]) / d[i];
          if (u > v) std::swap(u, v);
          t0 = std::max(t0, u);
          t1 = std::min(t1, v);
        }
        if (t0 <= t1) nearest = std::min(nearest, t0);
      }
      if (std::isfinite(nearest)) points.push_back((camera + nearest * d).cast<float>());
    }
  }
  return points;
}

// The arm keeps to space a camera saw. A box stands behind a low wall on the table. A camera right
// above the box saw only the box and the table around it: the wall's place was never seen, and the
// arm gets no plan through it. A planner to which unseen space is free plans one, whatever stands
// there. Once the head camera has looked around and seen the wall, the grasp posture over the wall
// is in seen space and no longer refused, and from a posture in front of the robot, where the views
// saw, the arm gets a plan around the wall. The way out of the tucked start stays unseen (the
// robot's side, which no head view sees).
TEST(ArmPlanner, ABoxBehindAWallNotSeenYetGetsNoPlanThroughItAndOneAroundItOnceSeen) {
  const ShippedRobot r = shipped();
  const std::vector<Block> scene{{{0.45, -0.45, 0.70}, {1.0, 0.45, 0.71}},     // the table top
                                 {{0.60, -0.025, 0.72}, {0.65, 0.025, 0.80}},  // the box
                                 {{0.50, -0.45, 0.72}, {0.51, 0.45, 0.84}},    // the wall before it
                                 {{-1.0, -1.5, -0.03}, {2.0, 1.5, -0.02}},     // the floor, below the base
                                 {{2.0, -1.5, -0.03}, {2.01, 1.5, 2.5}},       // the room's walls
                                 {{-1.0, 1.5, -0.03}, {2.0, 1.51, 2.5}},
                                 {{-1.0, -1.51, -0.03}, {2.0, -1.5, 2.5}}};
  const GraspProposal grasp = top_grasp();
  ArmPlanner planner(r.robot, GripperConfig{}, generous());
  const auto world_of = [&](const SceneMap& map, bool unseen_is_obstacle) {
    ArmCollisionWorld::Unseen u{nullptr, r.robot.home, 0.05, 0.3};
    if (unseen_is_obstacle) u.kept = &map;
    return ArmCollisionWorld(r.geometry, r.allowed, map.tree(), 0.002, 0.004, u);
  };

  SceneConfig room;
  room.workspace_min = {-0.5, -1.6, -0.1};
  room.workspace_max = {2.1, 1.6, 1.6};
  room.max_voxels = 20000000;  // the head's three wide views of the room hold millions
  SceneMap map(0.01, room);
  ASSERT_TRUE(map.insert(scan({0.625, 0.0, 1.3}, {0.625, 0.0, 0.7}, 0.15, scene), {0.625, 0.0, 1.3}));
  ASSERT_EQ(map.at({0.505, 0.0, 0.8}), Knowledge::Unknown) << "the wall is not seen yet";
  const ArmCollisionWorld blind = world_of(map, true);
  EXPECT_GT(blind.unseen_voxels(), 1000u);
  const ArmPlan refused = planner.plan(blind, r.robot.home, grasp);
  EXPECT_FALSE(refused.planned());
  EXPECT_NE(refused.status, ArmPlanStatus::StartInvalid) << refused.reason;
  EXPECT_NE(refused.reason.find("unseen space"), std::string::npos) << to_string(refused.status) << ": " << refused.reason;
  const ArmPlan careless = planner.plan(world_of(map, false), r.robot.home, grasp);
  ASSERT_TRUE(careless.planned()) << "unseen space counted free: " << careless.reason;
  const Eigen::VectorXd& at_grasp = careless.approach.points.back().position;
  EXPECT_TRUE(blind.collision(at_grasp)) << "the arm at the grasp stands in unseen space";

  const Eigen::Vector3d head(0.15, 0.0, 1.2);  // the head camera, looking around
  for (const Eigen::Vector3d& target : {Eigen::Vector3d(0.6, 0.0, 0.75), Eigen::Vector3d(0.45, 0.35, 0.8),
                                        Eigen::Vector3d(0.45, -0.35, 0.8),
                                        Eigen::Vector3d(1.0, 0.0, 1.3)}) {  // and ahead, where the elbow goes
    const auto fused = map.insert(scan(head, target, 0.75, scene), head);
    ASSERT_TRUE(fused) << fused.error();
  }
  ASSERT_EQ(map.at({0.505, 0.0, 0.8}), Knowledge::Occupied) << "the head camera saw the wall";
  const ArmCollisionWorld seen = world_of(map, true);
  const ArmCollisionWorld::Skip around_object{{planner.object_region(grasp, 0.01)}, true};
  EXPECT_FALSE(seen.collision(at_grasp, around_object)) << "the grasp posture is in seen space now";

  // From a posture in front of the robot, over the table, where the views saw, the arm now gets a
  // plan to the box, and it goes around the wall it saw.
  const ArmPlan over_table = planner.plan(world_of(map, false), r.robot.home, top_grasp({0.625, 0.3, 0.78}));
  ASSERT_TRUE(over_table.planned()) << over_table.reason;
  const Eigen::VectorXd in_view = over_table.to_pregrasp.points.back().position;
  ArmCollisionWorld::Unseen from_view{&map, in_view, 0.05, 0.3};
  const ArmCollisionWorld seen_from_view(r.geometry, r.allowed, map.tree(), 0.002, 0.004, from_view);
  const ArmPlan around = planner.plan(seen_from_view, in_view, grasp);
  ASSERT_TRUE(around.planned()) << to_string(around.status) << ": " << around.reason;
  for (const auto& point : around.to_pregrasp.points) {
    EXPECT_FALSE(seen_from_view.collision(point.position)) << "the way to the pre-grasp pose touches the wall or unseen space";
  }
  for (const auto& point : around.approach.points) {
    EXPECT_FALSE(seen_from_view.collision(point.position, around_object)) << "the approach touches the wall or unseen space";
  }
}

TEST(ArmPlanner, OutOfReachAndABadStartAreReportedAsSuch) {
  const ShippedRobot r = shipped();
  octomap::OcTree map = table_with_box();
  const ArmCollisionWorld world(r.geometry, r.allowed, map, 0.002);
  ArmPlanner planner(r.robot, GripperConfig{}, generous());

  const ArmPlan far = planner.plan(world, r.robot.home, top_grasp(Eigen::Vector3d(2.2, 0.0, 0.8)));
  EXPECT_EQ(far.status, ArmPlanStatus::OutOfReach) << far.reason;
  EXPECT_FALSE(far.reason.empty());

  Eigen::VectorXd outside = r.robot.home;
  outside[0] = -0.1;  // the torso lift below its travel
  const ArmPlan bad = planner.plan(world, outside, top_grasp());
  EXPECT_EQ(bad.status, ArmPlanStatus::StartInvalid) << bad.reason;

  // A start posture inside an obstacle.
  const Eigen::Vector3d tcp = r.robot.chain.forward(r.robot.home).translation();
  fill(map, tcp - Eigen::Vector3d::Constant(0.02), tcp + Eigen::Vector3d::Constant(0.02));
  const ArmCollisionWorld blocked(r.geometry, r.allowed, map, 0.002);
  const ArmPlan stuck = planner.plan(blocked, r.robot.home, top_grasp());
  EXPECT_EQ(stuck.status, ArmPlanStatus::StartInvalid) << stuck.reason;
  EXPECT_NE(stuck.reason.find("the map"), std::string::npos) << stuck.reason;
}

TEST(PlannerStage, RanksTheGraspsTheArmReachesFirstAndSaysWhyNotForTheOthers) {
  const octomap::OcTree map = table_with_box();
  PlannerConfig config;
  config.arm.enabled = true;
  config.arm.time_budget_s = 5;  // the test asks what is reachable, not how fast
  config.arm.grasp_time_budget_s = 2;
  const PlannerStage stage(GripperConfig{}, config);
  ASSERT_NE(stage.robot(), nullptr);
  // The proposer's best is out of the arm's reach (nothing is there: the gripper alone is clear).
  std::vector<GraspProposal> candidates{top_grasp(Eigen::Vector3d(2.2, 0.0, 0.8)), top_grasp()};
  candidates[0].confidence = 0.9;
  candidates[1].confidence = 0.8;
  const Plan plan = stage.plan(map, candidates);
  ASSERT_EQ(plan.grasps.size(), 2u);
  ASSERT_EQ(plan.arm.size(), 2u);
  EXPECT_EQ(plan.clear, 2u);
  EXPECT_EQ(plan.reachable, 1u);
  EXPECT_DOUBLE_EQ(plan.grasps[0].confidence, 0.8) << "the reachable one first";
  ASSERT_TRUE(plan.arm[0] && plan.arm[0]->planned()) << (plan.arm[0] ? plan.arm[0]->reason : "not planned");
  ASSERT_TRUE(plan.arm[1]);
  EXPECT_EQ(plan.arm[1]->status, ArmPlanStatus::OutOfReach);
  // Off, nothing is planned and the order is the proposer's.
  const Plan free = PlannerStage(GripperConfig{}, PlannerConfig{}).plan(map, candidates);
  EXPECT_TRUE(free.arm.empty());
  EXPECT_DOUBLE_EQ(free.grasps[0].confidence, 0.9);
  // A robot description that is not there is a start-up error naming it.
  config.arm.robot = "/nonexistent/robot.yaml";
  try {
    PlannerStage broken(GripperConfig{}, config);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.yaml"), std::string::npos) << e.what();
  }
}

TEST(ArmPlanner, AFlippedTakeEndsAtTheGraspTurnedHalfAboutItsApproach) {
  const ShippedRobot r = shipped();
  const octomap::OcTree map = table_with_box();
  const ArmCollisionWorld world(r.geometry, r.allowed, map, 0.002);
  ArmPlanner planner(r.robot, GripperConfig{}, generous());
  const GraspProposal grasp = top_grasp();
  const ArmPlan plan = planner.plan(world, r.robot.home, grasp, 0, ArmTake{true});
  ASSERT_TRUE(plan.planned()) << to_string(plan.status) << ": " << plan.reason;
  const Eigen::Isometry3d at = r.robot.chain.forward(plan.approach.points.back().position);
  const Eigen::Isometry3d flipped = arm_pose(grasp.T_base_grasp, true);
  EXPECT_LT((at.translation() - grasp.T_base_grasp.translation()).norm(), 1e-4);
  EXPECT_TRUE(at.linear().isApprox(flipped.linear(), 1e-4));
  // The same approach and closing line, the fingers on each other's contact.
  EXPECT_TRUE(at.linear().col(2).isApprox(grasp.T_base_grasp.linear().col(2), 1e-4));
  EXPECT_TRUE(at.linear().col(0).isApprox(-grasp.T_base_grasp.linear().col(0), 1e-4));
}

/// The box taken from behind, the approach pointing back at the robot: the fingers close along y
/// at the box's mid-height. The arm cannot turn its gripper back on itself there.
GraspProposal grasp_from_behind() {
  GraspProposal g;
  g.T_base_grasp.linear().col(0) = Eigen::Vector3d::UnitY();   // closing
  g.T_base_grasp.linear().col(1) = -Eigen::Vector3d::UnitZ();
  g.T_base_grasp.linear().col(2) = -Eigen::Vector3d::UnitX();  // approach: towards the robot
  g.T_base_grasp.translation() = Eigen::Vector3d(0.625, 0.0, 0.77);
  g.width = 0.05;
  g.confidence = 0.9;
  return g;
}

TEST(PlannerStage, ATurnedOrientationTheArmReachesIsChosenOverTheProposersWhichItDoesNot) {
  const octomap::OcTree map = table_with_box();
  PlannerConfig config;
  config.arm.enabled = true;
  config.arm.time_budget_s = 20;  // the test asks which orientation is reachable, not how fast
  config.arm.grasp_time_budget_s = 20;
  // IK solves counted, not timed, so that a loaded test machine solves them alike (100 attempts
  // are about 3 ms on an idle one).
  config.arm.turn_ik_attempts = 20;
  config.arm.ik_max_attempts = 100;
  config.arm.ik_time_budget_s = 1;
  const GraspProposal proposed = grasp_from_behind();

  // The proposer's orientation passes the gripper check, and the arm does not reach it.
  const ShippedRobot r = shipped();
  const ArmCollisionWorld world(r.geometry, r.allowed, map, config.collision_margin);
  ArmPlanner direct(r.robot, GripperConfig{}, generous());
  const ArmPlan own = direct.plan(world, r.robot.home, proposed);
  ASSERT_FALSE(own.planned()) << "the scene must be one where the proposer's orientation is unreachable";
  const ArmPlan own_flipped = direct.plan(world, r.robot.home, proposed, 0, ArmTake{true});
  ASSERT_FALSE(own_flipped.planned());

  const PlannerStage stage(GripperConfig{}, config);
  const Plan plan = stage.plan(map, {proposed});
  ASSERT_EQ(plan.grasps.size(), 1u);
  ASSERT_EQ(plan.choices.size(), 1u);
  EXPECT_EQ(plan.clear, 1u);
  ASSERT_EQ(plan.reachable, 1u) << (plan.arm[0] ? plan.arm[0]->reason : "not planned");
  const GraspChoice& choice = plan.choices[0];
  EXPECT_NE(choice.turn, 0.0);
  EXPECT_GT(choice.tried, 2) << "the proposer's orientation and its flip first";
  // Turned about the closing axis, nearest first: both contacts stay, the approach turns down
  // towards the table (a turn the other way approaches from below).
  const GraspProposal& kept = plan.grasps[0];
  EXPECT_TRUE(kept.T_base_grasp.translation().isApprox(proposed.T_base_grasp.translation(), 1e-9));
  EXPECT_TRUE(kept.T_base_grasp.linear().col(0).isApprox(proposed.T_base_grasp.linear().col(0), 1e-9));
  EXPECT_TRUE(kept.T_base_grasp.isApprox(turned(proposed, choice.turn).T_base_grasp, 1e-9));
  EXPECT_LT(kept.T_base_grasp.linear().col(2).z(), 0) << "approaching from above";
  EXPECT_DOUBLE_EQ(kept.confidence, proposed.confidence);
  // The plan is the kept orientation's: it ends there.
  const Eigen::Isometry3d at = stage.robot()->chain.forward(plan.arm[0]->approach.points.back().position);
  EXPECT_TRUE(at.isApprox(arm_pose(kept.T_base_grasp, choice.flipped), 1e-4));

  // Without turns the same contact is unreachable.
  config.arm.turn_step_deg = 0;
  config.arm.flip = false;
  const Plan only_own = PlannerStage(GripperConfig{}, config).plan(map, {proposed});
  ASSERT_EQ(only_own.grasps.size(), 1u);
  EXPECT_EQ(only_own.reachable, 0u);
  EXPECT_EQ(only_own.choices[0].tried, 1);
  EXPECT_TRUE(only_own.grasps[0].T_base_grasp.isApprox(proposed.T_base_grasp));
}

TEST(PlannerStage, ACandidateWhoseOwnOrientationCollidesIsTakenTurned) {
  // A board 10 cm above the box: the gripper cannot come down onto it, but it can come from the
  // side and lift it 7 cm.
  octomap::OcTree map = table_with_box();
  fill(map, Eigen::Vector3d(0.45, -0.45, 0.90), Eigen::Vector3d(0.80, 0.45, 0.91));
  PlannerConfig config;
  config.arm.enabled = true;
  config.arm.time_budget_s = 20;
  config.arm.grasp_time_budget_s = 20;
  // IK solves counted, not timed, so that a loaded test machine solves them alike (100 attempts
  // are about 3 ms on an idle one).
  config.arm.turn_ik_attempts = 20;
  config.arm.ik_max_attempts = 100;
  config.arm.ik_time_budget_s = 1;
  const GraspProposal proposed = top_grasp();

  config.arm.turn_step_deg = 0;
  const Plan own = PlannerStage(GripperConfig{}, config).plan(map, {proposed});
  EXPECT_TRUE(own.grasps.empty());
  EXPECT_EQ(own.rejected.size(), 1u);

  config.arm.turn_step_deg = 15;
  const Plan plan = PlannerStage(GripperConfig{}, config).plan(map, {proposed});
  ASSERT_EQ(plan.grasps.size(), 1u);
  EXPECT_TRUE(plan.rejected.empty());
  EXPECT_EQ(plan.clear, 1u);
  EXPECT_TRUE(plan.grasps[0].collision_free);
  ASSERT_EQ(plan.reachable, 1u) << (plan.arm[0] ? plan.arm[0]->reason : "not planned");
  const double turn = plan.choices[0].turn;
  EXPECT_GE(std::abs(turn), M_PI / 6 - 1e-9) << "nearer turns reach the board on the approach";
  EXPECT_LE(std::abs(turn), M_PI / 2 + 1e-9);
  // Turned about the closing axis: the contacts stay.
  const GraspProposal& t = plan.grasps[0];
  EXPECT_TRUE(t.T_base_grasp.translation().isApprox(proposed.T_base_grasp.translation()));
  EXPECT_TRUE(t.T_base_grasp.linear().col(0).isApprox(proposed.T_base_grasp.linear().col(0)));
  EXPECT_NEAR(t.T_base_grasp.linear().col(2).dot(proposed.T_base_grasp.linear().col(2)), std::cos(turn), 1e-9);
  EXPECT_TRUE(t.T_camera_grasp.isApprox(proposed.T_camera_grasp * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitX())));
}

}  // namespace
}  // namespace graspd::planner
