#include "graspd/bench/protocol.hpp"

#include <chrono>
#include <cmath>

#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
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

}  // namespace

ProtocolReport run_in_process(const ProtocolConfig& p, Config config,
                              const std::function<void(int, int, const ProtocolReport&)>& progress,
                              const std::function<void(const AttemptView&)>& on_attempt) {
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
      if (on_attempt) on_attempt({report.log.back(), depth, frame.T_world_camera, grasps});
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

void write_markdown_report(const ProtocolReport& r, const std::string& dir, const std::vector<std::string>& overlays) {
  // Failure causes as a bar chart.
  const int bar_h = 28, width = 640, label_w = 170;
  cv::Mat3b chart(static_cast<int>(r.outcomes.size()) * bar_h + 20, width, cv::Vec3b(255, 255, 255));
  int row = 0, most = 1;
  for (const auto& [outcome, n] : r.outcomes) most = std::max(most, n);
  for (const auto& [outcome, n] : r.outcomes) {
    const int y = 10 + row++ * bar_h;
    const int w = (width - label_w - 60) * n / most;
    const cv::Scalar colour = outcome == "success" ? cv::Scalar(80, 170, 60) : cv::Scalar(60, 90, 210);
    cv::rectangle(chart, cv::Rect(label_w, y + 4, std::max(w, 1), bar_h - 8), colour, cv::FILLED);
    cv::putText(chart, outcome, cv::Point(8, y + bar_h - 9), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(chart, std::to_string(n), cv::Point(label_w + w + 6, y + bar_h - 9), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::imwrite(dir + "/outcomes.png", chart);

  const auto pct = [](double v) { return fmt::format("{:.1f} %", 100 * v); };
  std::ofstream md(dir + "/report.md");
  md << fmt::format("# graspd benchmark: {} n = {}, proposer {}\n\n", r.config.protocol, r.config.objects, r.config.proposer);
  md << fmt::format("{} scenes, seed {}, sensor noise {}.\n\n", r.config.scenes, r.config.seed, r.config.noise ? "on" : "off");
  md << "| GSR | CR | VCR | fitness | attempts | successes | objects | ever visible |\n|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  md << fmt::format("| {} | {} | {} | {:.3f} | {} | {} | {} | {} |\n\n", pct(r.gsr()), pct(r.cr()), pct(r.vcr()),
                    r.fitness(), r.attempts, r.successes, r.objects, r.visible);
  md << "## Outcomes of the attempts\n\n![outcomes](outcomes.png)\n\n| outcome | attempts |\n|---|---:|\n";
  for (const auto& [outcome, n] : r.outcomes) md << fmt::format("| {} | {} |\n", outcome, n);
  md << "\n## Success per object shape (attempts whose contact was on that shape)\n\n| shape | attempts | successes | rate |\n|---|---:|---:|---:|\n";
  for (const auto& [shape, counts] : r.per_shape) {
    md << fmt::format("| {} | {} | {} | {} |\n", shape, counts.first, counts.second,
                      pct(counts.first ? double(counts.second) / counts.first : 0.0));
  }
  const auto j = r.to_json();
  md << fmt::format("\n## Latency\n\nproposer p50 {:.1f} ms, p99 {:.1f} ms; planner p50 {:.1f} ms; grasp trial p50 {:.0f} ms, p99 {:.0f} ms.\n",
                    j["latency"]["proposer"]["p50_ms"].get<double>(), j["latency"]["proposer"]["p99_ms"].get<double>(),
                    j["latency"]["planner"]["p50_ms"].get<double>(), j["latency"]["trial"]["p50_ms"].get<double>(),
                    j["latency"]["trial"]["p99_ms"].get<double>());
  if (!overlays.empty()) {
    md << "\n## First attempts (proposals on the depth the proposer saw; best in green)\n\n";
    for (const auto& o : overlays) md << "![" << o << "](" << o << ")\n";
  }
}

}  // namespace graspd::bench
