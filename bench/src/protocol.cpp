#include "graspd/bench/protocol.hpp"

#include <chrono>
#include <cmath>

#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>

#include "graspd/common/latency.hpp"
#include "graspd/inference/proposer.hpp"
#include "graspd/perception/collision_map.hpp"
#include "graspd/perception/depth_frame.hpp"
#include "graspd/planner/grasp_checker.hpp"
#include "graspd/sim/episode.hpp"
#include "graspd/sim/grasp_trial.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::bench {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

}  // namespace

ProtocolReport run_in_process(const ProtocolConfig& p, Config config,
                              const std::function<void(int, int, const ProtocolReport&)>& progress) {
  if (p.protocol != "tabletop") throw std::invalid_argument("in-process protocol '" + p.protocol + "' is not available yet");
  config.inference.proposer = p.proposer;
  config.inference.random_seed = p.seed;
  auto proposer = inference::make_proposer(config.inference, config.gripper);
  const planner::GraspChecker checker(config.gripper, config.planner);
  const sim::TrialConfig trial_config;
  const PinholeCamera camera = sim::thesis_camera();

  ProtocolReport report;
  report.config = p;
  sim::EpisodeConfig episode_config;
  episode_config.objects = p.objects;
  episode_config.max_consecutive_failures = p.max_consecutive_failures;
  episode_config.noise = p.noise;
  episode_config.camera_distance = p.camera_distance;
  episode_config.camera_phi_deg = p.camera_phi_deg;
  for (int k = 0; k < p.scenes; ++k) {
    sim::TabletopEpisode episode(episode_config, p.seed, k);
    report.objects += episode.initial_objects();
    std::map<int, std::string> shape_of;
    for (const auto& o : episode.scene().objects) shape_of[o.id] = o.shape;
    while (!episode.done()) {
      Attempt a;
      a.scene = k;
      const auto frame = episode.next_frame();
      // Perception, inference and planner exactly as the service chains them.
      cv::Mat1f depth = frame.image.depth.clone();
      perception::clip_depth_range(depth, config.perception.min_depth, config.perception.max_depth);
      const auto t0 = Clock::now();
      std::vector<GraspProposal> grasps = proposer->propose({depth, camera, {}});
      a.proposer_ms = ms_since(t0);
      a.proposals = static_cast<int>(grasps.size());
      const auto t1 = Clock::now();
      const auto map = perception::build_collision_map(depth, camera, frame.T_world_camera,
                                                       config.perception.octomap_resolution,
                                                       config.perception.octomap_pixel_stride);
      const GraspProposal* chosen = nullptr;
      for (auto& g : grasps) {
        g.set_base_from_camera(frame.T_world_camera);
        if (checker.check(*map, g) == planner::GraspCheck::Clear) {
          chosen = &g;
          break;
        }
      }
      a.planner_ms = ms_since(t1);
      if (!chosen) {
        a.outcome = grasps.empty() ? "no proposal" : "no plan";
        episode.record_failure();
      } else {
        // Which object the grasp was meant for: the one under its visible contact pixel.
        const int target = frame.image.mask(chosen->v, chosen->u);
        const sim::TrialResult r = episode.execute(chosen->T_base_grasp, chosen->width, config.gripper, trial_config);
        a.outcome = sim::to_string(r.outcome);
        a.object_id = r.object_id;
        a.trial_s = r.wall_time_s;
        if (shape_of.count(target)) {
          auto& [tries, wins] = report.per_shape[shape_of[target]];
          ++tries;
          wins += r.outcome == sim::TrialOutcome::Success;
        }
      }
      ++report.attempts;
      ++report.outcomes[a.outcome];
      if (a.outcome == "success") {
        ++report.successes;
        ++report.cleared;
      }
      report.log.push_back(a);
    }
    report.visible += static_cast<int>(episode.ever_visible().size());
    if (progress) progress(k + 1, p.scenes, report);
  }
  return report;
}

nlohmann::json ProtocolReport::to_json() const {
  std::vector<double> proposer_ms, planner_ms, trial_s;
  double proposals = 0;
  for (const auto& a : log) {
    proposer_ms.push_back(a.proposer_ms);
    planner_ms.push_back(a.planner_ms);
    if (a.trial_s > 0) trial_s.push_back(a.trial_s);
    proposals += a.proposals;
  }
  nlohmann::json shapes = nlohmann::json::object();
  for (const auto& [shape, counts] : per_shape) shapes[shape] = {{"attempts", counts.first}, {"successes", counts.second}};
  const auto stats = [](const std::vector<double>& v, double scale) {
    return nlohmann::json{{"p50_ms", quantile(v, 0.5) * scale}, {"p99_ms", quantile(v, 0.99) * scale}};
  };
  return {{"protocol", config.protocol},
          {"proposer", config.proposer},
          {"objects_per_scene", config.objects},
          {"scenes", config.scenes},
          {"seed", config.seed},
          {"noise", config.noise},
          {"attempts", attempts},
          {"successes", successes},
          {"objects", objects},
          {"cleared", cleared},
          {"visible", visible},
          {"gsr", gsr()},
          {"cr", cr()},
          {"vcr", vcr()},
          {"fitness", fitness()},
          {"outcomes", outcomes},
          {"per_shape", shapes},
          {"proposals_per_frame", log.empty() ? 0.0 : proposals / log.size()},
          {"latency", {{"proposer", stats(proposer_ms, 1.0)}, {"planner", stats(planner_ms, 1.0)},
                       {"trial", stats(trial_s, 1000.0)}}}};
}

}  // namespace graspd::bench
