#include "graspd/planner/arm_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include <fmt/format.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <spdlog/spdlog.h>

#include "graspd/common/gripper.hpp"
#include "graspd/kinematics/ik.hpp"

namespace graspd::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

using Clock = std::chrono::steady_clock;

/// OMPL's messages in graspd's log (its own handler prints to stdout), its informational chatter
/// (a line per solve) at debug.
class SpdlogOutput : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char*, int) override {
    switch (level) {
      case ompl::msg::LOG_ERROR: spdlog::error("OMPL: {}", text); break;
      case ompl::msg::LOG_WARN: spdlog::warn("OMPL: {}", text); break;
      default: spdlog::debug("OMPL: {}", text); break;
    }
  }
};

void route_ompl_messages() {
  static SpdlogOutput handler;
  static std::once_flag once;
  std::call_once(once, [] {
    ompl::msg::useOutputHandler(&handler);
    ompl::msg::setLogLevel(ompl::msg::LOG_DEBUG);
  });
}

Eigen::VectorXd to_eigen(const ob::State* s, int dof) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  Eigen::VectorXd q(dof);
  for (int i = 0; i < dof; ++i) q[i] = v->values[i];
  return q;
}

/// OMPL's motion checks through the world's clearance-stepped ones (OMPL's own discrete checks at
/// a fixed resolution miss thin obstacles or cost thousands of checks per motion).
class WorldMotionValidator : public ob::MotionValidator {
 public:
  WorldMotionValidator(const ob::SpaceInformationPtr& si, const ArmCollisionWorld& world)
      : ob::MotionValidator(si), world_(world), dof_(world.chain().dof()) {}

  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    if (!si_->satisfiesBounds(b)) {
      ++invalid_;
      return false;
    }
    const bool free = !world_.motion_collision(to_eigen(a, dof_), to_eigen(b, dof_));
    ++(free ? valid_ : invalid_);
    return free;
  }

  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    const Eigen::VectorXd qa = to_eigen(a, dof_), qb = to_eigen(b, dof_);
    const auto hit = world_.motion_collision(qa, qb);
    if (!hit) {
      ++valid_;
      return true;
    }
    ++invalid_;
    // The last configuration before the contact, a resolution's worth of the motion back.
    const double back = std::max(0.0, hit->at - 0.01);
    if (last_valid.first) si_->getStateSpace()->interpolate(a, b, back, last_valid.first);
    last_valid.second = back;
    return false;
  }

 private:
  const ArmCollisionWorld& world_;
  int dof_;
};

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "RRT") return std::make_shared<og::RRT>(si);
  if (name == "BiTRRT") return std::make_shared<og::BiTRRT>(si);
  if (name == "KPIECE1") return std::make_shared<og::KPIECE1>(si);
  if (name == "LBKPIECE1") return std::make_shared<og::LBKPIECE1>(si);
  if (name == "PRM") return std::make_shared<og::PRM>(si);
  return std::make_shared<og::RRTConnect>(si);
}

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
  kinematics::IkSolver ik;

  Impl(const kinematics::RobotDescription& r, const GripperConfig& g, const ArmPlannerOptions& o)
      : robot(r), gripper(g), options(o), ik(r.chain, {}, o.seed) {}

  /// The joint positions along Cartesian poses from q0 (each IK seeded by the one before), every
  /// step checked; empty with the reason when the line is lost or blocked.
  std::vector<Eigen::VectorXd> line(const ArmCollisionWorld& world, const Eigen::VectorXd& q0,
                                    const std::vector<Eigen::Isometry3d>& poses,
                                    const std::vector<ArmCollisionWorld::Box>& ignore, std::string& why) {
    std::vector<Eigen::VectorXd> out{q0};
    for (const Eigen::Isometry3d& pose : poses) {
      const kinematics::IkResult r = ik.solve(pose, out.back());
      if (!r.solved()) {
        why = "IK loses the straight line: " + r.reason;
        return {};
      }
      const double jump = (r.q - out.back()).cwiseAbs().maxCoeff();
      if (jump > options.max_joint_jump) {
        why = fmt::format("the arm would flip on the straight line (a joint moves {:.2f} between waypoints)", jump);
        return {};
      }
      if (const auto hit = world.motion_collision(out.back(), r.q, ignore)) {
        why = describe(hit->contact);
        return {};
      }
      out.push_back(r.q);
    }
    return out;
  }

  /// A joint-space path from start to goal: the straight motion when it is free, else OMPL's.
  std::vector<Eigen::VectorXd> transit(const ArmCollisionWorld& world, const Eigen::VectorXd& start,
                                       const Eigen::VectorXd& goal, Clock::time_point deadline) {
    if (!world.motion_collision(start, goal)) return {start, goal};
    const int dof = world.chain().dof();
    auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(dof));
    ob::RealVectorBounds bounds(static_cast<unsigned>(dof));
    for (int j = 0; j < dof; ++j) {
      const kinematics::Joint& joint = world.chain().joints()[static_cast<size_t>(j)];
      const bool continuous = joint.type == kinematics::Joint::Type::Continuous;
      bounds.setLow(static_cast<unsigned>(j), continuous ? -M_PI : joint.lower);
      bounds.setHigh(static_cast<unsigned>(j), continuous ? M_PI : joint.upper);
    }
    space->setBounds(bounds);
    og::SimpleSetup setup(space);
    const ob::SpaceInformationPtr si = setup.getSpaceInformation();
    setup.setStateValidityChecker([&world, dof](const ob::State* s) { return !world.collision(to_eigen(s, dof)); });
    si->setMotionValidator(std::make_shared<WorldMotionValidator>(si, world));
    setup.setPlanner(make_planner(options.planner, si));
    ob::ScopedState<> from(space), to(space);
    for (int j = 0; j < dof; ++j) {
      from[static_cast<unsigned>(j)] = start[j];
      to[static_cast<unsigned>(j)] = goal[j];
    }
    setup.setStartAndGoalStates(from, to);
    setup.setup();
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0) return {};
    const ob::PlannerStatus solved = setup.solve(left);
    if (solved != ob::PlannerStatus::EXACT_SOLUTION) return {};
    const double simplify = std::min(options.simplify_time_s, std::chrono::duration<double>(deadline - Clock::now()).count());
    if (simplify > 0) setup.simplifySolution(simplify);
    std::vector<Eigen::VectorXd> path;
    for (const ob::State* s : setup.getSolutionPath().getStates()) path.push_back(to_eigen(s, dof));
    return path;
  }
};

ArmPlanner::ArmPlanner(const kinematics::RobotDescription& robot, const GripperConfig& gripper,
                       ArmPlannerOptions options)
    : impl_(std::make_unique<Impl>(robot, gripper, options)) {
  route_ompl_messages();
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

ArmPlan ArmPlanner::plan(const ArmCollisionWorld& world, const Eigen::VectorXd& start, const GraspProposal& grasp) {
  const auto t0 = Clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(impl_->options.time_budget_s));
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

  const GraspMotion motion = grasp_motion(impl_->gripper, grasp.T_base_grasp, impl_->options.cartesian_step);
  const std::vector<ArmCollisionWorld::Box> object{object_region(grasp, world.voxel_size())};
  const std::vector<Eigen::Isometry3d> back_out(motion.approach.rbegin(), motion.approach.rend());

  // A posture at the grasp from which both straight lines can be followed: the first IK from the
  // start posture (the nearest), then from random ones.
  ArmPlanStatus failed = ArmPlanStatus::NoIk;
  std::string why = "no IK solution at the grasp pose";
  std::vector<Eigen::VectorXd> approach, lift;
  for (int attempt = 0; attempt < impl_->options.grasp_ik_attempts && Clock::now() < deadline; ++attempt) {
    const Eigen::VectorXd seed = attempt == 0 ? start : impl_->ik.random_configuration();
    const kinematics::IkResult at = impl_->ik.solve(grasp.T_base_grasp, seed);
    if (at.status == kinematics::IkResult::Status::OutOfReach) return fail(ArmPlanStatus::OutOfReach, at.reason);
    if (!at.solved()) continue;
    if (const auto hit = world.collision(at.q, object)) {
      failed = std::max(failed, ArmPlanStatus::GraspCollides);
      if (failed == ArmPlanStatus::GraspCollides) why = "at the grasp " + describe(*hit);
      continue;
    }
    std::string reason;
    approach = impl_->line(world, at.q, back_out, object, reason);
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
    lift = impl_->line(world, at.q, motion.lift, object, reason);
    if (lift.empty()) {
      approach.clear();
      failed = std::max(failed, ArmPlanStatus::LiftBlocked);
      if (failed == ArmPlanStatus::LiftBlocked) why = "on the lift " + reason;
      continue;
    }
    break;
  }
  if (approach.empty()) return fail(failed, why);
  std::reverse(approach.begin(), approach.end());  // pre-grasp first

  const std::vector<Eigen::VectorXd> path = impl_->transit(world, start, approach.front(), deadline);
  if (path.empty()) {
    return fail(ArmPlanStatus::NoPath, fmt::format("{} found no collision-free path to the pre-grasp posture in {:.2f} s",
                                                   impl_->options.planner, impl_->options.time_budget_s));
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
