#include "graspd/planner/planner_stage.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <optional>
#include <thread>

#include <octomap/OcTree.h>
#include <spdlog/spdlog.h>

#include "graspd/common/sight_lines.hpp"
#include "graspd/planner/scene_map.hpp"
#include "graspd/planner/supports.hpp"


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

namespace {

/// The grasp with its frame moved by `T_grasp_moved` (given in the grasp frame), in the base
/// and the camera frame alike.
GraspProposal moved(const GraspProposal& grasp, const Eigen::Isometry3d& T_grasp_moved) {
  GraspProposal out = grasp;
  out.T_base_grasp = grasp.T_base_grasp * T_grasp_moved;
  out.T_camera_grasp = grasp.T_camera_grasp * T_grasp_moved;
  return out;
}

}  // namespace

GraspProposal turned(const GraspProposal& grasp, double angle) {
  if (angle == 0) return grasp;
  return moved(grasp, Eigen::Isometry3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX())));
}

GraspProposal backed_off(const GraspProposal& grasp, double distance) {
  return moved(grasp, Eigen::Isometry3d(Eigen::Translation3d(0, 0, -distance)));
}

std::vector<double> turn_angles(double step_deg, double max_deg) {
  std::vector<double> turns{0};
  if (step_deg <= 0) return turns;
  for (int k = 1; k * step_deg <= max_deg + 1e-9; ++k) {
    const double deg = k * step_deg;
    if (deg >= 180 - 1e-9) {  // +180 and -180 are one turn
      turns.push_back(M_PI);
      break;
    }
    turns.push_back(deg * M_PI / 180);
    turns.push_back(-deg * M_PI / 180);
  }
  return turns;
}

std::vector<std::pair<double, bool>> PlannerStage::orientations() const {
  const ArmPlanningConfig& c = config_.arm;
  std::vector<std::pair<double, bool>> out;
  for (double t : turn_angles(c.turn_step_deg, c.max_turn_deg)) {
    out.emplace_back(t, false);
    if (c.flip) out.emplace_back(t, true);
  }
  return out;
}

namespace {

using Orientations = std::vector<std::pair<double, bool>>;

/// A candidate the arm is planned for, and what came of it.
struct ArmCandidate {
  size_t index = 0;            ///< into the candidates
  double first_clear = 0;      ///< the nearest turn that passes the gripper check
  GraspProposal grasp;         ///< as published: the orientation reached, else the nearest clear one
  std::optional<ArmPlan> plan;  ///< the reached orientation's, else the first tried's
  GraspChoice choice;
};

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

/// The free gripper's plan: the clear grasps in the proposer's order, then (publish_colliding)
/// the others, flagged.
Plan gripper_plan(const std::vector<GraspProposal>& candidates, const std::vector<GraspCheck>& outcome,
                  bool publish_colliding) {
  Plan out;
  std::vector<GraspProposal> colliding;
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (candidates[i].collision_free) {
      out.grasps.push_back(candidates[i]);
    } else {
      ++out.rejected[outcome[i]];
      if (publish_colliding) colliding.push_back(candidates[i]);
    }
  }
  out.clear = out.grasps.size();
  out.grasps.insert(out.grasps.end(), colliding.begin(), colliding.end());
  return out;
}

/// The best top_k candidates with a clear orientation: their own, or the nearest clear turn.
std::vector<ArmCandidate> choose_for_arm(const GraspChecker& checker, const octomap::OcTree& map,
                                         const std::vector<GraspProposal>& candidates, const SeenSpace* seen,
                                         const Orientations& turns, int top_k) {
  std::vector<ArmCandidate> chosen;
  for (size_t i = 0; i < candidates.size() && chosen.size() < static_cast<size_t>(top_k); ++i) {
    std::optional<double> clear;
    if (candidates[i].collision_free) {
      clear = 0.0;
    } else {
      for (const auto& [turn, flipped] : turns) {
        if (turn == 0 || flipped) continue;  // a flip passes the gripper check as its turn does
        if (checker.check(map, turned(candidates[i], turn), seen) == GraspCheck::Clear) {
          clear = turn;
          break;
        }
      }
    }
    if (!clear) continue;
    ArmCandidate a;
    a.index = i;
    a.first_clear = *clear;
    a.grasp = turned(candidates[i], *clear);
    a.grasp.collision_free = true;
    chosen.push_back(std::move(a));
  }
  return chosen;
}

/// What planning one candidate for the arm needs.
struct ArmPlanning {
  const GraspChecker& checker;
  const ArmPlanningConfig& config;
  const ArmCollisionWorld& world;
  const octomap::OcTree& map;
  const SeenSpace* seen;
  const Orientations& turns;
  const Eigen::VectorXd& from;
  Clock::time_point deadline;  ///< the frame's

  /// The candidate's orientations from the nearest clear one on (the nearer ones were checked and
  /// collide), until one is reached or its budget is spent.
  void plan_one(ArmPlanner& planner, const GraspProposal& proposed, ArmCandidate& a) const {
    const auto grasp_deadline = std::min(deadline, Clock::now() + seconds(config.grasp_time_budget_s));
    std::map<double, bool> clear{{a.first_clear, true}};
    const auto nearest = std::find(turns.begin(), turns.end(), std::make_pair(a.first_clear, false));
    for (auto it = nearest; it != turns.end(); ++it) {
      const auto [turn, flipped] = *it;
      const double left = std::chrono::duration<double>(grasp_deadline - Clock::now()).count();
      if (left <= 0) break;
      const GraspProposal g = turned(proposed, turn);
      auto known = clear.find(turn);
      if (known == clear.end()) known = clear.emplace(turn, checker.check(map, g, seen) == GraspCheck::Clear).first;
      if (!known->second) continue;
      const bool own = turn == 0 && !flipped;
      ArmPlan p = planner.plan(world, from, g, left, ArmTake{flipped, own ? 0 : config.turn_ik_attempts});
      ++a.choice.tried;
      if (p.planned()) {
        a.grasp = g;
        a.grasp.collision_free = true;
        a.choice.turn = turn;
        a.choice.flipped = flipped;
        a.plan = std::move(p);
        return;
      }
      // A start posture that touches something, or a grasp beyond the arm's stretch, is not
      // mended by another orientation of the same contact.
      const bool hopeless = p.status == ArmPlanStatus::StartInvalid || p.status == ArmPlanStatus::OutOfReach;
      if (!a.plan) a.plan = std::move(p);  // why the nearest clear orientation is not reached
      if (hopeless) break;
    }
    a.choice.turn = a.first_clear;
  }

  /// Every chosen candidate, on config.threads threads against the one world, within the frame's
  /// budget; each thread has its own planner (IK restarts and OMPL draw random numbers).
  void plan_all(const kinematics::RobotDescription& robot, const GripperConfig& gripper,
                const std::vector<GraspProposal>& candidates, std::vector<ArmCandidate>& chosen) const {
    std::atomic<size_t> next{0};
    std::vector<std::exception_ptr> failed(static_cast<size_t>(std::max(1, config.threads)));
    const auto plan_some = [&](int thread) {
      ArmPlannerOptions o;
      o.planner = config.planner;
      o.cartesian_step = config.cartesian_step;
      o.seed = static_cast<uint64_t>(thread) + 1;
      o.ik_time_budget_s = config.ik_time_budget_s;
      o.ik_max_attempts = config.ik_max_attempts;
      ArmPlanner planner(robot, gripper, o);
      for (size_t i = next++; i < chosen.size(); i = next++) {
        if (Clock::now() >= deadline) break;
        plan_one(planner, candidates[chosen[i].index], chosen[i]);
      }
    };
    const auto work = [&](int thread) noexcept {
      try {
        plan_some(thread);
      } catch (...) {
        failed[static_cast<size_t>(thread)] = std::current_exception();
      }
    };
    const int threads =
        static_cast<int>(std::min<size_t>(static_cast<size_t>(config.threads), std::max<size_t>(chosen.size(), 1)));
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& t : pool) t.join();
    for (const auto& e : failed) {
      if (e) std::rethrow_exception(e);
    }
  }
};

/// The arm's plan as published: reachable first, then not planned, then unreachable, each in the
/// proposer's order; the clear candidates beyond the chosen ones are not planned; then
/// (publish_colliding) the colliding ones.
void rank_for_arm(Plan& out, std::vector<ArmCandidate>& chosen, const std::vector<GraspProposal>& candidates,
                  const std::vector<GraspCheck>& outcome, bool publish_colliding) {
  struct Ranked {
    GraspProposal grasp;
    std::optional<ArmPlan> plan;
    GraspChoice choice;
    size_t index;
  };
  std::vector<bool> taken(candidates.size(), false);
  std::vector<Ranked> all;
  for (auto& a : chosen) {
    taken[a.index] = true;
    all.push_back({std::move(a.grasp), std::move(a.plan), a.choice, a.index});
  }
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (!taken[i] && candidates[i].collision_free) all.push_back({candidates[i], std::nullopt, {}, i});
  }
  const auto rank = [](const Ranked& r) { return !r.plan ? 1 : r.plan->planned() ? 0 : 2; };
  std::stable_sort(all.begin(), all.end(), [&](const Ranked& a, const Ranked& b) {
    return rank(a) != rank(b) ? rank(a) < rank(b) : a.index < b.index;
  });
  for (auto& r : all) {
    out.grasps.push_back(std::move(r.grasp));
    if (r.plan && r.plan->planned()) ++out.reachable;
    out.arm.push_back(std::move(r.plan));
    out.choices.push_back(r.choice);
  }
  out.clear = out.grasps.size();
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (taken[i] || candidates[i].collision_free) continue;
    ++out.rejected[outcome[i]];
    if (publish_colliding) {
      out.grasps.push_back(candidates[i]);
      out.arm.emplace_back();
      out.choices.emplace_back();
    }
  }
}

}  // namespace

Plan PlannerStage::plan(const octomap::OcTree& map, std::vector<GraspProposal> candidates,
                        const Eigen::VectorXd* start, const SeenSpace* seen) const {
  // The surfaces the frame saw from above, whose unseen body every check below takes as solid.
  std::optional<Supports> supports;
  SeenSpace with_supports;
  if (config_.support.thickness > 0 && seen && seen->frame && !seen->frame->empty()) {
    supports.emplace(map, *seen->frame, config_.support);
    with_supports = *seen;
    with_supports.supports = &*supports;
    seen = &with_supports;
  }
  std::vector<GraspCheck> outcome(candidates.size());
  size_t backed = 0, turned_clear = 0, clear = 0;
  // With the arm, its own turns (choose_for_arm) take a colliding candidate turned.
  const std::vector<double> gripper_turns =
      arm_ ? std::vector<double>{0} : turn_angles(config_.turn_step_deg, config_.max_turn_deg);
  const bool prefer_seen = config_.unseen_space == "prefer";
  std::vector<char> through_unseen(candidates.size(), 0);
  // Candidate i taken planner.back_off back along its approach where that is clear; what the check
  // found there (none without a back-off).
  const auto back_off = [&](size_t i) -> std::optional<GraspCheck> {
    if (config_.back_off <= 0) return std::nullopt;
    GraspProposal back = backed_off(candidates[i], config_.back_off);
    const GraspCheck found = checker_.check(map, back, seen, config_.unseen_space);
    if (found == GraspCheck::Clear) {
      candidates[i] = std::move(back);
      outcome[i] = GraspCheck::Clear;
      ++backed;
    }
    return found;
  };
  for (size_t i = 0; i < candidates.size(); ++i) {
    outcome[i] = checker_.check(map, candidates[i], seen);
    const bool collides = outcome[i] != GraspCheck::Clear && outcome[i] != GraspCheck::FromBelow &&
                          outcome[i] != GraspCheck::ApproachUnseen;
    const std::optional<GraspCheck> backed_found = collides ? back_off(i) : std::nullopt;
    // Once planner.turn_until_clear grasps are clear, the best ones are known: no more turns.
    const bool turn = clear < static_cast<size_t>(config_.turn_until_clear);
    for (size_t k = 1; turn && k < gripper_turns.size() && outcome[i] != GraspCheck::Clear; ++k) {
      GraspProposal t = turned(candidates[i], gripper_turns[k]);
      if (checker_.check(map, t, seen, config_.turn_unseen_space) != GraspCheck::Clear) continue;
      candidates[i] = std::move(t);
      outcome[i] = GraspCheck::Clear;
      ++turned_clear;
    }
    if (outcome[i] == GraspCheck::Clear) ++clear;
    if (prefer_seen && outcome[i] != GraspCheck::Clear) {
      // The last resort, the thesis's rule: the proposer's own orientation with unseen space free,
      // else its back-off. The check looks at unseen space last, so one it refused for unseen
      // space alone is clear with unseen space free, and any other refusal stands.
      if (outcome[i] == GraspCheck::ApproachUnseen) {
        outcome[i] = GraspCheck::Clear;
      } else if (backed_found == GraspCheck::ApproachUnseen) {
        candidates[i] = backed_off(candidates[i], config_.back_off);
        outcome[i] = GraspCheck::Clear;
        ++backed;
      }
      through_unseen[i] = outcome[i] == GraspCheck::Clear;
    }
    candidates[i].collision_free = outcome[i] == GraspCheck::Clear;
  }
  size_t last_resort = 0;
  if (prefer_seen) {  // the grasps clear only with unseen space free after all the others
    std::vector<GraspProposal> sorted;
    std::vector<GraspCheck> sorted_outcome;
    for (const char last : {0, 1}) {
      for (size_t i = 0; i < candidates.size(); ++i) {
        if (through_unseen[i] != last) continue;
        sorted.push_back(std::move(candidates[i]));
        sorted_outcome.push_back(outcome[i]);
      }
    }
    last_resort = static_cast<size_t>(std::count(through_unseen.begin(), through_unseen.end(), 1));
    candidates = std::move(sorted);
    outcome = std::move(sorted_outcome);
  }
  if (!arm_) {
    Plan out = gripper_plan(candidates, outcome, config_.publish_colliding);
    out.backed_off = backed;
    out.turned = turned_clear;
    out.through_unseen = last_resort;
    return out;
  }

  const ArmPlanningConfig& c = config_.arm;
  const auto t0 = Clock::now();
  const Orientations turns = orientations();
  std::vector<ArmCandidate> chosen = choose_for_arm(checker_, map, candidates, seen, turns, c.top_k);

  // With planner.arm.unseen_space "obstacle", the arm keeps to the space seen free in a stream's kept map.
  Plan out;
  const Eigen::VectorXd from = start ? *start : arm_->robot.home;
  const auto t_world = Clock::now();
  ArmCollisionWorld::Unseen unseen;
  if (seen && seen->kept && c.unseen_space == "obstacle") unseen = {seen->kept, from, c.self_padding, c.shoulder_space};
  // The arm's links need no finer map than the kept one's (planner.scene.resolution): a frame's
  // finer map is taken at that resolution for them, a quarter of the voxels at 5 mm into 1 cm.
  std::unique_ptr<octomap::OcTree> coarse;
  if (map.getResolution() < config_.scene.resolution) coarse = coarser_map(map, config_.scene.resolution);
  const ArmCollisionWorld world(arm_->geometry, arm_->allowed, coarse ? *coarse : map, config_.collision_margin,
                                c.motion_resolution, unseen);
  out.arm_world_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_world).count();
  const ArmPlanning planning{checker_, c, world, map, seen, turns, from, t0 + seconds(c.time_budget_s)};
  planning.plan_all(arm_->robot, gripper_, candidates, chosen);

  rank_for_arm(out, chosen, candidates, outcome, config_.publish_colliding);
  out.backed_off = backed;
  out.turned = turned_clear;
  out.through_unseen = last_resort;
  out.arm_start = from;
  out.arm_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return out;
}

}  // namespace graspd::planner
