#include "ompl_setup.hpp"

#include <mutex>

#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <spdlog/spdlog.h>

namespace graspd::planner::internal {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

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

}  // namespace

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
  if (name == "RRTConnect") return std::make_shared<og::RRTConnect>(si);
  return nullptr;
}

std::unique_ptr<og::SimpleSetup> joint_space_setup(const ArmCollisionWorld& world, const Eigen::VectorXd& start,
                                                   const Eigen::VectorXd& goal, const std::string& planner) {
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
  auto setup = std::make_unique<og::SimpleSetup>(space);
  const ob::SpaceInformationPtr si = setup->getSpaceInformation();
  setup->setStateValidityChecker([&world, dof](const ob::State* s) { return !world.collision(to_eigen(s, dof)); });
  si->setMotionValidator(std::make_shared<WorldMotionValidator>(si, world));
  if (auto p = make_planner(planner, si)) setup->setPlanner(p);
  ob::ScopedState<> from(space), to(space);
  for (int j = 0; j < dof; ++j) {
    from[static_cast<unsigned>(j)] = start[j];
    to[static_cast<unsigned>(j)] = goal[j];
  }
  setup->setStartAndGoalStates(from, to);
  return setup;
}

}  // namespace graspd::planner::internal
