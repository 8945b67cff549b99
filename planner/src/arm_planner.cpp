#include "graspd/planner/arm_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <ompl/geometric/PathSimplifier.h>

#include "ompl_setup.hpp"

#include "graspd/common/gripper.hpp"
#include "graspd/kinematics/ik.hpp"
#include "graspd/planner/config.hpp"

namespace graspd::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

using Clock = std::chrono::steady_clock;
using internal::to_eigen;

std::string describe(const ArmCollisionWorld::Contact& c) { return c.link + " touches " + c.other; }

}  // namespace

const char* to_string(ArmPlanStatus status) {
  switch (status) {
    case ArmPlanStatus::Planned: return "planned";
    case ArmPlanStatus::StartInvalid: return "start invalid";
    case ArmPlanStatus::OutOfReach: return "out of reach";
    case ArmPlanStatus::NoIk: return "no IK solution";
    case ArmPlanStatus::GraspCollides: return "arm collides at the grasp";
    case ArmPlanStatus::ApproachBlocked: return "approach blocked";
    case ArmPlanStatus::LiftBlocked: return "lift blocked";
    case ArmPlanStatus::NoPath: return "no path";
  }
  return "?";
}

struct ArmPlanner::Impl {
  kinematics::RobotDescription robot;
  GripperConfig gripper;
  ArmPlannerOptions options;
  kinematics::IkSolver ik;    ///< at the grasp: restarts find other postures
  kinematics::IkSolver step;  ///< along a line: from the previous waypoint's posture only

  static kinematics::IkOptions at_grasp(const ArmPlannerOptions& o) {
    kinematics::IkOptions ik;
    ik.time_budget_s = o.ik_time_budget_s;
    ik.max_attempts = o.ik_max_attempts;
    return ik;
  }
  static kinematics::IkOptions stepping() {
    kinematics::IkOptions o;
    o.max_attempts = 1;
    o.iterations_per_attempt = 50;
    return o;
  }

  Impl(const kinematics::RobotDescription& r, const GripperConfig& g, const ArmPlannerOptions& o)
      : robot(r), gripper(g), options(o), ik(r.chain, at_grasp(o), o.seed), step(r.chain, stepping(), o.seed) {}

  /// The joint positions along Cartesian poses from q0 (each IK seeded by the one before), every
  /// step checked; empty with the reason when the line is lost or blocked.
  std::vector<Eigen::VectorXd> line(const ArmCollisionWorld& world, const Eigen::VectorXd& q0,
                                    const std::vector<Eigen::Isometry3d>& poses, const ArmCollisionWorld::Skip& skip,
                                    std::string& why) {
    std::vector<Eigen::VectorXd> out{q0};
    for (const Eigen::Isometry3d& pose : poses) {
      kinematics::IkResult r = step.solve(pose, out.back());
      // Stuck at a joint limit: restarts may find a posture near the last one (a far one is refused
      // below as a flip).
      if (!r.solved()) r = ik.solve(pose, out.back());
      if (!r.solved()) {
        why = "IK loses the straight line: " + r.reason;
        return {};
      }
      const double jump = (r.q - out.back()).cwiseAbs().maxCoeff();
      if (jump > options.max_joint_jump) {
        why = fmt::format("the arm would flip on the straight line (a joint moves {:.2f} between waypoints)", jump);
        return {};
      }
      if (const auto hit = world.motion_collision(out.back(), r.q, skip)) {
        why = describe(hit->contact);
        return {};
      }
      out.push_back(r.q);
    }
    return out;
  }

  /// A joint-space path from start to goal: the straight motion when it is free, else OMPL's.
  std::vector<Eigen::VectorXd> transit(const ArmCollisionWorld& world, const Eigen::VectorXd& start,
                                       const Eigen::VectorXd& goal, Clock::time_point deadline, ArmPlan& plan) {
    if (!world.motion_collision(start, goal)) return {start, goal};
    plan.used_ompl = true;
    const int dof = world.chain().dof();
    const std::unique_ptr<og::SimpleSetup> joint_space = internal::joint_space_setup(world, start, goal, options.planner);
    og::SimpleSetup& setup = *joint_space;
    const ob::SpaceInformationPtr si = setup.getSpaceInformation();
    setup.setup();
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0) return {};
    const ob::PlannerStatus solved = setup.solve(left);
    if (solved != ob::PlannerStatus::EXACT_SOLUTION) return {};
    const double simplify = std::min(options.simplify_time_s, std::chrono::duration<double>(deadline - Clock::now()).count());
    const auto t_simplify = Clock::now();
    og::PathGeometric& solution = setup.getSolutionPath();
    // Not SimpleSetup::simplifySolution: it runs every pass at least once whatever the time (260 ms
    // on a shelf); a path simplified only partly is as valid.
    if (simplify > 0) og::PathSimplifier(si).simplify(solution, simplify, false);
    plan.simplify_s = std::chrono::duration<double>(Clock::now() - t_simplify).count();
    std::vector<Eigen::VectorXd> path;
    for (const ob::State* s : solution.getStates()) path.push_back(to_eigen(s, dof));
    return path;
  }
};

ArmPlanner::ArmPlanner(const kinematics::RobotDescription& robot, const GripperConfig& gripper,
                       ArmPlannerOptions options)
    : impl_(std::make_unique<Impl>(robot, gripper, options)) {
  internal::route_ompl_messages();
  const auto& known = ArmPlanningConfig::planners();
  if (std::find(known.begin(), known.end(), options.planner) == known.end()) {
    throw std::invalid_argument("'" + options.planner + "' is not an OMPL planner graspd knows (" +
                                ArmPlanningConfig::planner_list() + ")");
  }
}
ArmPlanner::~ArmPlanner() = default;
ArmPlanner::ArmPlanner(ArmPlanner&&) noexcept = default;
ArmPlanner& ArmPlanner::operator=(ArmPlanner&&) noexcept = default;

const ArmPlannerOptions& ArmPlanner::options() const { return impl_->options; }

ArmCollisionWorld::Box ArmPlanner::object_region(const GraspProposal& grasp, double voxel_size) const {
  const GripperBox held = GripperGeometry::approaching(impl_->gripper).held(grasp.width);
  const double grow = 0.5 * std::sqrt(3.0) * voxel_size;
  ArmCollisionWorld::Box box;
  box.T_base_box = grasp.T_base_grasp * Eigen::Translation3d(held.centre());
  box.size = held.size() + Eigen::Vector3d::Constant(2 * grow);
  return box;
}

Eigen::Isometry3d arm_pose(const Eigen::Isometry3d& T_base_grasp, bool flipped) {
  return flipped ? flipped_about_approach(T_base_grasp) : T_base_grasp;
}

ArmPlan ArmPlanner::plan(const ArmCollisionWorld& world, const Eigen::VectorXd& start, const GraspProposal& grasp,
                         double time_budget_s, ArmTake take) {
  const auto t0 = Clock::now();
  const double budget = time_budget_s > 0 ? time_budget_s : impl_->options.time_budget_s;
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(budget));
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  ArmPlan plan;
  const auto fail = [&](ArmPlanStatus status, std::string reason) {
    plan.status = status;
    plan.reason = std::move(reason);
    plan.planning_time_s = elapsed();
    return plan;
  };
  const kinematics::KinematicChain& chain = world.chain();
  if (start.size() != chain.dof() || !chain.within_limits(start, 1e-6)) {
    return fail(ArmPlanStatus::StartInvalid, "the start posture leaves the joint limits");
  }
  if (const auto hit = world.collision(start)) {
    return fail(ArmPlanStatus::StartInvalid, "at the start posture " + describe(*hit));
  }

  // The approach runs along z and the lift straight up: a flipped take follows the same lines.
  const Eigen::Isometry3d T_tcp = arm_pose(grasp.T_base_grasp, take.flipped);
  const GraspMotion motion = grasp_motion(impl_->gripper, T_tcp, impl_->options.cartesian_step);
  // On the approach and the lift the object is no obstacle, and the gripper check has checked the
  // gripper's own links against the map (with its model of the object between the fingers).
  const ArmCollisionWorld::Skip around_object{{object_region(grasp, world.voxel_size())}, true};
  const std::vector<Eigen::Isometry3d> back_out(motion.approach.rbegin(), motion.approach.rend());

  // A posture at the grasp from which both straight lines can be followed: the first IK from the
  // start posture (the nearest), then from random ones.
  ArmPlanStatus failed = ArmPlanStatus::NoIk;
  std::string why = "no IK solution at the grasp pose";
  std::vector<Eigen::VectorXd> approach, lift;
  const int attempts = take.ik_attempts > 0 ? take.ik_attempts : impl_->options.grasp_ik_attempts;
  for (int attempt = 0; attempt < attempts && Clock::now() < deadline; ++attempt) {
    const Eigen::VectorXd seed = attempt == 0 ? start : impl_->ik.random_configuration();
    const kinematics::IkResult at = impl_->ik.solve(T_tcp, seed);
    if (at.status == kinematics::IkResult::Status::OutOfReach) return fail(ArmPlanStatus::OutOfReach, at.reason);
    if (!at.solved()) continue;
    if (const auto hit = world.collision(at.q, around_object)) {
      failed = std::max(failed, ArmPlanStatus::GraspCollides);
      if (failed == ArmPlanStatus::GraspCollides) why = "at the grasp " + describe(*hit);
      continue;
    }
    std::string reason;
    approach = impl_->line(world, at.q, back_out, around_object, reason);
    if (approach.empty()) {
      failed = std::max(failed, ArmPlanStatus::ApproachBlocked);
      if (failed == ArmPlanStatus::ApproachBlocked) why = "on the approach " + reason;
      continue;
    }
    // The pre-grasp posture itself is checked with the object as an obstacle: the gripper must
    // stand clear of it before the approach.
    if (const auto hit = world.collision(approach.back())) {
      approach.clear();
      failed = std::max(failed, ArmPlanStatus::ApproachBlocked);
      if (failed == ArmPlanStatus::ApproachBlocked) why = "at the pre-grasp pose " + describe(*hit);
      continue;
    }
    lift = impl_->line(world, at.q, motion.lift, around_object, reason);
    if (lift.empty()) {
      approach.clear();
      failed = std::max(failed, ArmPlanStatus::LiftBlocked);
      if (failed == ArmPlanStatus::LiftBlocked) why = "on the lift " + reason;
      continue;
    }
    break;
  }
  plan.lines_s = elapsed();
  if (approach.empty()) return fail(failed, why);
  std::reverse(approach.begin(), approach.end());  // pre-grasp first
  plan.start = start;
  plan.pregrasp = approach.front();

  const std::vector<Eigen::VectorXd> path = impl_->transit(world, start, approach.front(), deadline, plan);
  plan.transit_s = elapsed() - plan.lines_s;
  if (path.empty()) {
    return fail(ArmPlanStatus::NoPath, fmt::format("{} found no collision-free path to the pre-grasp posture in {:.2f} s",
                                                   impl_->options.planner, budget));
  }
  const auto& a_max = impl_->robot.max_acceleration;
  const double period = impl_->options.sample_period;
  plan.to_pregrasp = kinematics::time_parameterise(chain, a_max, path, kinematics::Timing::StopAtWaypoints, period);
  plan.approach = kinematics::time_parameterise(chain, a_max, approach, kinematics::Timing::Continuous, period);
  plan.lift = kinematics::time_parameterise(chain, a_max, lift, kinematics::Timing::Continuous, period);
  plan.status = ArmPlanStatus::Planned;
  plan.planning_time_s = elapsed();
  return plan;
}

}  // namespace graspd::planner
