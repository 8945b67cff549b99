#include "graspd/planner/planner_stage.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <thread>

#include <spdlog/spdlog.h>


namespace graspd::planner {

namespace {
using Clock = std::chrono::steady_clock;
}


PlannerStage::PlannerStage(const GripperConfig& gripper, const PlannerConfig& planner)
    : checker_(gripper, planner), gripper_(gripper), config_(planner) {
  if (!planner.arm.enabled) return;
  if (const auto errors = planner.arm.validate(); !errors.empty()) throw ConfigError(errors.front());
  arm_ = std::make_unique<ArmRobot>(load_arm_robot(planner.arm.robot));
  spdlog::info("arm planning: {} ({} -> {}, {} joints), top {} grasps in {:.2f} s, {}", arm_->robot.yaml_path,
               arm_->robot.chain.base_link(), arm_->robot.chain.tip_link(), arm_->robot.chain.dof(),
               planner.arm.top_k, planner.arm.time_budget_s, planner.arm.planner);
}

PlannerStage::~PlannerStage() = default;

const kinematics::RobotDescription* PlannerStage::robot() const { return arm_ ? &arm_->robot : nullptr; }

Plan PlannerStage::plan(const octomap::OcTree& map, std::vector<GraspProposal> candidates,
                        const Eigen::VectorXd* start) const {
  Plan out;
  std::vector<GraspProposal> colliding;
  for (auto& g : candidates) {
    const GraspCheck outcome = checker_.check(map, g);
    g.collision_free = outcome == GraspCheck::Clear;
    if (g.collision_free) {
      out.grasps.push_back(g);
    } else {
      ++out.rejected[outcome];
      if (config_.publish_colliding) colliding.push_back(g);
    }
  }
  out.clear = out.grasps.size();
  if (arm_) {
    // The best collision-free grasps planned on all threads against one world, within the frame's
    // budget; each thread has its own planner (IK restarts and OMPL draw random numbers).
    const ArmPlanningConfig& c = config_.arm;
    const auto t0 = Clock::now();
    const ArmCollisionWorld world(arm_->geometry, arm_->allowed, map, config_.collision_margin, c.motion_resolution);
    out.arm_world_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(c.time_budget_s));
    const Eigen::VectorXd from = start ? *start : arm_->robot.home;
    const size_t n = std::min(out.grasps.size(), static_cast<size_t>(c.top_k));
    std::vector<std::optional<ArmPlan>> plans(out.grasps.size());
    std::atomic<size_t> next{0};
    std::vector<std::exception_ptr> failed(static_cast<size_t>(std::max(1, c.threads)));
    const auto plan_some = [&](int thread) {
      ArmPlannerOptions o;
      o.planner = c.planner;
      o.cartesian_step = c.cartesian_step;
      o.seed = static_cast<uint64_t>(thread) + 1;
      ArmPlanner planner(arm_->robot, gripper_, o);
      for (size_t i = next++; i < n; i = next++) {
        const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
        if (left <= 0) break;
        plans[i] = planner.plan(world, from, out.grasps[i], std::min(left, c.grasp_time_budget_s));
      }
    };
    const auto work = [&](int thread) noexcept {
      try {
        plan_some(thread);
      } catch (...) {
        failed[static_cast<size_t>(thread)] = std::current_exception();
      }
    };
    const int threads = static_cast<int>(std::min<size_t>(static_cast<size_t>(c.threads), std::max<size_t>(n, 1)));
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& t : pool) t.join();
    for (const auto& e : failed) {
      if (e) std::rethrow_exception(e);
    }

    // Reachable first, then not planned, then unreachable; each in the proposer's order.
    std::vector<size_t> order;
    for (int rank = 0; rank < 3; ++rank) {
      for (size_t i = 0; i < out.clear; ++i) {
        const int r = !plans[i] ? 1 : plans[i]->planned() ? 0 : 2;
        if (r == rank) order.push_back(i);
      }
    }
    std::vector<GraspProposal> ranked;
    for (size_t i : order) {
      ranked.push_back(out.grasps[i]);
      out.arm.push_back(std::move(plans[i]));
      if (out.arm.back() && out.arm.back()->planned()) ++out.reachable;
    }
    out.grasps = std::move(ranked);
    out.arm.resize(out.grasps.size() + colliding.size());
    out.arm_start = from;
    out.arm_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  }
  out.grasps.insert(out.grasps.end(), colliding.begin(), colliding.end());
  return out;
}

}  // namespace graspd::planner
