#include "graspd/bench/arm_benchmark.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <vector>

#include <spdlog/spdlog.h>

#include "graspd/bench/pipeline.hpp"
#include "graspd/bench/protocol.hpp"
#include "graspd/common/latency.hpp"
#include "graspd/formats/files.hpp"
#include "graspd/planner/arm_robot.hpp"
#include "graspd/planner/ompl_comparison.hpp"
#include "graspd/sim/episode.hpp"
#include "graspd/sim/furniture.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::bench {

namespace {

nlohmann::json summary(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return {{"count", v.size()},
          {"p50", quantile(v, 0.5)},
          {"p99", quantile(v, 0.99)},
          {"max", v.empty() ? 0.0 : *std::max_element(v.begin(), v.end())},
          {"mean", v.empty() ? 0.0 : sum / static_cast<double>(v.size())}};
}

struct Group {
  int frames = 0, planned = 0, reachable = 0, frames_with_reachable = 0;
  std::map<std::string, int> statuses;
  std::map<std::string, std::vector<std::string>> examples;  // a few reasons per status
  std::vector<double> planning_ms, planning_ms_reachable, stage_ms, world_ms, pipeline_ms;
  std::vector<double> lines_ms, transit_ms, simplify_ms;  // of the reachable grasps
  int ompl = 0;  // reachable grasps whose straight motion to the pre-grasp pose was blocked

  nlohmann::json json() const {
    return {{"frames", frames},
            {"planned", planned},
            {"reachable", reachable},
            {"reachable_share", planned > 0 ? static_cast<double>(reachable) / planned : 0.0},
            {"frames_with_reachable", frames_with_reachable},
            {"statuses", statuses},
            {"examples", examples},
            {"planning_ms", summary(planning_ms)},
            {"planning_ms_reachable", summary(planning_ms_reachable)},
            {"lines_ms", summary(lines_ms)},
            {"transit_ms", summary(transit_ms)},
            {"simplify_ms", summary(simplify_ms)},
            {"used_ompl", ompl},
            {"planner_stage_ms", summary(stage_ms)},
            {"arm_world_ms", summary(world_ms)},
            {"pipeline_ms", summary(pipeline_ms)}};
  }
};

}  // namespace

nlohmann::json run_arm_benchmark(const ArmBenchmarkOptions& o, Config config) {
  config.planner.arm.enabled = true;
  Pipeline pipeline(config);
  ProtocolConfig p;
  p.protocol = o.protocol;
  p.objects = o.objects;
  p.seed = o.seed;
  p.noise = o.noise;
  const sim::EpisodeConfig episodes = episode_config(p);
  Group all;
  std::map<std::string, Group> kinds;
  std::map<std::string, planner::PlannerRuns> compared;
  int queries = 0;
  // The planner stage's robot again, for the comparison's own collision worlds.
  const std::optional<planner::ArmRobot> robot =
      o.compare_planners.empty() ? std::nullopt : std::optional(planner::load_arm_robot(config.planner.arm.robot));
  for (int scene = 0; scene < o.scenes; ++scene) {
    sim::Episode episode(episodes, o.seed, scene);
    const sim::Episode::Frame frame = episode.next_frame();
    const Eigen::Isometry3d T_world_base = episodes.protocol == sim::Protocol::Tabletop
                                               ? sim::robot_base_pose(episode.tabletop(), o.base_radius)
                                               : sim::robot_base_pose(episode.domestic().furniture,
                                                                      frame.T_world_camera, o.base_radius);
    formats::DepthRequest request;
    request.depth = formats::depth_to_millimetres(frame.image.depth);
    request.camera = formats::camera_info(sim::thesis_camera(), T_world_base.inverse() * frame.T_world_camera);
    const auto answer = pipeline.answer(request);
    if (!answer) {
      spdlog::warn("scene {}: the pipeline refused the frame: {}", scene, answer.error());
      continue;
    }
    for (Group* g : {&all, &kinds[episode.kind()]}) {
      ++g->frames;
      g->stage_ms.push_back(answer->planner_ms);
      g->world_ms.push_back(answer->arm_world_ms);
      g->pipeline_ms.push_back(answer->perception_ms + answer->inference_ms + answer->planner_ms);
      g->frames_with_reachable += answer->reachable > 0;
      for (const auto& plan : answer->arm) {
        if (!plan) continue;
        ++g->planned;
        ++g->statuses[planner::to_string(plan->status)];
        auto& examples = g->examples[planner::to_string(plan->status)];
        if (!plan->planned() && examples.size() < 3) examples.push_back(plan->reason);
        g->planning_ms.push_back(1e3 * plan->planning_time_s);
        if (plan->planned()) {
          ++g->reachable;
          g->planning_ms_reachable.push_back(1e3 * plan->planning_time_s);
          g->lines_ms.push_back(1e3 * plan->lines_s);
          g->transit_ms.push_back(1e3 * plan->transit_s);
          g->simplify_ms.push_back(1e3 * plan->simplify_s);
          g->ompl += plan->used_ompl;
        }
      }
    }
    if (robot && answer->map) {
      const planner::ArmCollisionWorld world(robot->geometry, robot->allowed, *answer->map,
                                             config.planner.collision_margin, config.planner.arm.motion_resolution);
      for (const auto& plan : answer->arm) {
        if (!plan || plan->pregrasp.size() == 0 || (plan->planned() && !plan->used_ompl)) continue;
        ++queries;
        for (auto& runs : planner::compare_planners(world, plan->start, plan->pregrasp, o.compare_planners,
                                                    o.compare_runs, o.compare_time_s, o.ompl_log)) {
          auto& total = compared[runs.planner];
          total.planner = runs.planner;
          total.runs += runs.runs;
          total.solved += runs.solved;
          total.times_s.insert(total.times_s.end(), runs.times_s.begin(), runs.times_s.end());
        }
      }
    }
    spdlog::info("scene {} ({}): {} proposals, {} clear, {} of {} planned reachable, planner stage {:.1f} ms", scene,
                 episode.kind(), answer->proposals, answer->clear, answer->reachable,
                 std::count_if(answer->arm.begin(), answer->arm.end(), [](const auto& a) { return a.has_value(); }),
                 answer->planner_ms);
  }
  nlohmann::json r = all.json();
  r["protocol"] = o.protocol;
  r["scenes"] = o.scenes;
  r["seed"] = o.seed;
  r["proposer"] = pipeline.proposer_name();
  r["top_k"] = config.planner.arm.top_k;
  r["time_budget_s"] = config.planner.arm.time_budget_s;
  r["grasp_time_budget_s"] = config.planner.arm.grasp_time_budget_s;
  r["planner"] = config.planner.arm.planner;
  r["threads"] = config.planner.arm.threads;
  for (const auto& [kind, g] : kinds) r["per_kind"][kind] = g.json();
  if (!o.compare_planners.empty()) {
    r["compared_queries"] = queries;
    r["compare_runs"] = o.compare_runs;
    r["compare_time_s"] = o.compare_time_s;
    for (const auto& [name, runs] : compared) {
      std::vector<double> ms;
      for (double t : runs.times_s) ms.push_back(1e3 * t);
      r["planners"][name] = {{"runs", runs.runs},
                             {"solved", runs.solved},
                             {"solved_share", runs.runs > 0 ? static_cast<double>(runs.solved) / runs.runs : 0.0},
                             {"time_ms", summary(ms)}};
    }
  }
  return r;
}

}  // namespace graspd::bench
