#include "graspd/bench/protocol.hpp"

#include <chrono>
#include <cmath>
#include <random>
#include <set>

#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>

#include "graspd/common/latency.hpp"
#include "graspd/inference/proposer.hpp"
#include "graspd/perception/collision_map.hpp"
#include "graspd/perception/depth_frame.hpp"
#include "graspd/planner/grasp_checker.hpp"
#include "graspd/sim/depth_noise.hpp"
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
  for (int k = 0; k < p.scenes; ++k) {
    // The scene depends on the seed and its index only: every proposer sees the same scenes.
    const uint64_t scene_seed = p.seed * 1000003u + static_cast<uint64_t>(k);
    sim::TabletopScene scene = sim::make_tabletop_scene(p.objects, scene_seed);
    std::mt19937_64 rng(scene_seed ^ 0x5bd1e995u);
    report.objects += static_cast<int>(scene.objects.size());
    std::set<int> visible;
    std::map<int, std::string> shape_of;
    for (const auto& o : scene.objects) shape_of[o.id] = o.shape;
    int failures = 0;
    while (!scene.objects.empty() && failures < p.max_consecutive_failures) {
      Attempt a;
      a.scene = k;
      const double theta = std::uniform_real_distribution<double>(0, 2 * M_PI)(rng);
      const Eigen::Isometry3d T_world_camera =
          sim::camera_on_sphere(scene.workspace_centre, p.camera_distance, p.camera_phi_deg * M_PI / 180, theta);
      auto image = scene.ray_cast_scene().render(camera, T_world_camera);
      if (p.noise) image.depth = sim::add_depth_noise(image.depth, camera.fx, {}, rng());
      for (int v = 0; v < image.mask.rows; ++v)
        for (int u = 0; u < image.mask.cols; ++u)
          if (image.mask(v, u) >= 2 && !std::isnan(image.depth(v, u))) visible.insert(image.mask(v, u));

      // Perception, inference and planner exactly as the service chains them.
      cv::Mat1f depth = image.depth.clone();
      perception::clip_depth_range(depth, config.perception.min_depth, config.perception.max_depth);
      const auto t0 = Clock::now();
      std::vector<GraspProposal> grasps = proposer->propose({depth, camera, {}});
      a.proposer_ms = ms_since(t0);
      a.proposals = static_cast<int>(grasps.size());
      const auto t1 = Clock::now();
      const auto map = perception::build_collision_map(depth, camera, T_world_camera, config.perception.octomap_resolution,
                                                       config.perception.octomap_pixel_stride);
      const GraspProposal* chosen = nullptr;
      for (auto& g : grasps) {
        g.set_base_from_camera(T_world_camera);
        if (checker.check(*map, g) == planner::GraspCheck::Clear) {
          chosen = &g;
          break;
        }
      }
      a.planner_ms = ms_since(t1);
      if (grasps.empty()) {
        a.outcome = "no proposal";
      } else if (!chosen) {
        a.outcome = "no plan";
      } else {
        const sim::TrialResult r = sim::run_grasp_trial(scene, chosen->T_base_grasp, chosen->width, config.gripper, trial_config);
        a.outcome = sim::to_string(r.outcome);
        a.object_id = r.object_id;
        a.trial_s = r.wall_time_s;
        // Which object the grasp was meant for: the one under its visible contact pixel.
        const int target = image.mask(chosen->v, chosen->u);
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
        failures = 0;
        // The grasped object leaves the scene.
        for (auto it = scene.objects.begin(); it != scene.objects.end(); ++it) {
          if (it->id == a.object_id) {
            scene.objects.erase(it);
            break;
          }
        }
      } else {
        ++failures;
      }
      report.log.push_back(a);
    }
    report.visible += static_cast<int>(visible.size());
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
