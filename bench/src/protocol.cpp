#include "graspd/bench/protocol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graspd/bench/pipeline.hpp"
#include "graspd/common/latency.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/formats/files.hpp"
#include "graspd/sim/arm_executor.hpp"
#include "graspd/sim/episode.hpp"
#include "graspd/sim/grasp_trial.hpp"
#include "graspd/sim/head_views.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::bench {

sim::EpisodeConfig episode_config(const ProtocolConfig& p) {
  sim::EpisodeConfig c;
  c.protocol = sim::parse_protocol(p.protocol);
  c.objects = p.objects;
  c.max_consecutive_failures = p.failure_limit();
  c.noise = p.noise;
  c.camera_distance = p.camera_distance;
  c.camera_phi_deg = p.camera_phi_deg;
  c.catalog = sim::load_object_set(p.object_set, sim::parse_object_scaling(p.object_scaling));
  return c;
}

namespace {

/// The service's pipeline (bench::Pipeline: the workers' stage code, chained in one process) on
/// sim::Episode scenes, each frame packed as graspd-mockrobot sends it (16UC1 millimetres).
class InProcessBackend final : public Backend {
 public:
  InProcessBackend(const ProtocolConfig& p, Config config)
      : protocol_(p), config_(with_proposer(std::move(config), p)), pipeline_(config_) {
    episode_config_ = episode_config(p);  // loads the object set once
    if (p.executor == "arm") {
      arm_ = sim::arm_executor(config_);
      head_.emplace(*arm_, p.views, p.base_radius, p.base_clearance);
    }
  }

  static Config with_proposer(Config c, const ProtocolConfig& p) {
    c.inference.proposer = p.proposer;
    c.inference.random_seed = p.seed;
    if (p.executor == "arm") c.planner.arm.enabled = true;
    if (p.executor == "arm" && p.views > 0) c.perception.map = "kept";
    return c;
  }

  Scene load_scene(int index) override {
    episode_ = std::make_unique<sim::Episode>(episode_config_, protocol_.seed, index);
    if (head_) head_->forget();  // a new scene: what the robot saw of the last one is no more
    Scene s;
    s.kind = episode_->kind();
    for (const auto& o : episode_->objects()) s.shapes[o.id] = o.shape;
    return s;
  }

  Observation observe() override {
    sim::Episode::Frame frame;
    int views = 0;
    if (arm_) {
      // The robot stands at the table (always the same place) or in front of the furniture where
      // the protocol's camera would have been, its head turned to the workspace or the support;
      // where it comes to stand anew it looks around first (sim::RobotHead).
      const sim::HeadStream stream{[&] { pipeline_.clear_map(sim::kHeadStream); },
                                   [&](const sim::Episode::Frame& f, const sim::RobotStance& stance) {
                                     // A view graspd refuses adds nothing to the map; the attempt's
                                     // own frame gets the answer.
                                     return static_cast<bool>(pipeline_.look(request_of(f, stance.T_world_base)));
                                   }};
      sim::RobotHead::Attempt a = head_->next(*episode_, episode_->next_view(), stream);
      T_world_base_ = a.stance.T_world_base;
      views = a.views_sent;
      frame = std::move(a.frame);
    } else {
      frame = episode_->next_frame();
    }
    formats::DepthRequest request = request_of(frame, T_world_base_);
    Observation o;
    o.views = views;
    o.T_world_camera = frame.T_world_camera;
    o.mask = frame.image.mask;
    auto answer = pipeline_.answer(request);
    if (!answer) {
      o.failure = "service error: invalid_frame";
      o.failure_detail = answer.error();
      request.depth.convertTo(o.depth, CV_32F, 0.001);
      episode_->record_failure();
      return o;
    }
    o.depth = answer->depth;
    o.grasps = std::move(answer->grasps);
    o.proposals = static_cast<int>(answer->proposals);
    o.proposer_ms = answer->inference_ms;
    o.planner_ms = answer->planner_ms;
    o.rejections = answer->rejected;
    o.backed_off = static_cast<int>(answer->backed_off);
    o.turned = static_cast<int>(answer->turned);
    o.through_unseen = static_cast<int>(answer->through_unseen);
    // Grasps in the world frame (the base's where the free gripper runs) for the overlays and
    // the trial.
    for (auto& g : o.grasps) {
      g.T_base_grasp = T_world_base_ * g.T_base_grasp;
      g.contact_base = T_world_base_ * g.contact_base;
    }
    if (arm_) {
      // Reachable grasps come first: the best of them is executed along its planned motion.
      for (const auto& plan : answer->arm) o.arm_planned += plan.has_value();
      o.arm_reachable = static_cast<int>(answer->reachable);
      if (answer->reachable > 0) {
        const planner::ArmPlan& plan = *answer->arm.front();
        motion_ = {T_world_base_, plan.to_pregrasp, plan.approach, plan.lift};
        o.chosen = 0;
        if (!answer->choices.empty()) {
          o.chosen_turned = answer->choices.front().turn != 0;
          o.chosen_flipped = answer->choices.front().flipped;
        }
      }
    } else if (answer->clear > 0) {
      o.chosen = 0;
    }
    if (o.chosen < 0) {
      o.failure = answer->proposals == 0 ? "no proposal" : answer->clear == 0 ? "no plan" : "unreachable";
      const auto planned = std::find_if(answer->arm.begin(), answer->arm.end(), [](const auto& a) { return a; });
      if (arm_ && planned != answer->arm.end()) {
        o.failure_detail = "best planned grasp: " + std::string(planner::to_string((*planned)->status)) + ": " +
                           (*planned)->reason;
      }
      episode_->record_failure();
    }
    return o;
  }

  Execution execute(const GraspProposal& g) override {
    const sim::TrialResult r = arm_ ? episode_->execute(*arm_, {g.T_base_grasp, g.width, &motion_})
                                    : episode_->execute(gripper_, {g.T_base_grasp, g.width});
    return {sim::to_string(r.outcome), r.object_id, r.wall_time_s, r.detail, r.force_evaluations};
  }

  int visible_objects() override { return static_cast<int>(episode_->ever_visible().size()); }

  /// A frame as graspd-mockrobot sends it: 16UC1 millimetres, the camera in the base frame, on the
  /// head camera's stream where graspd keeps its map.
  formats::DepthRequest request_of(const sim::Episode::Frame& frame, const Eigen::Isometry3d& T_world_base) const {
    formats::DepthRequest request;
    request.depth = formats::depth_to_millimetres(frame.image.depth);
    request.camera = formats::camera_info(sim::thesis_camera(), T_world_base.inverse() * frame.T_world_camera);
    if (arm_ && protocol_.views > 0) request.stream_id = sim::kHeadStream;
    return request;
  }

 private:
  ProtocolConfig protocol_;
  Config config_;
  Pipeline pipeline_;
  sim::FreeFlyingGripper gripper_{config_.gripper};
  std::optional<sim::ArmExecutor> arm_;             ///< executor "arm"
  std::optional<sim::RobotHead> head_;              ///< executor "arm"
  Eigen::Isometry3d T_world_base_ = Eigen::Isometry3d::Identity();  ///< the service's base frame
  sim::ArmMotion motion_;                           ///< of the grasp chosen last
  sim::EpisodeConfig episode_config_;
  std::unique_ptr<sim::Episode> episode_;
};

}  // namespace

int ProtocolConfig::failure_limit() const {
  return max_consecutive_failures > 0 ? max_consecutive_failures : sim::default_max_failures(sim::parse_protocol(protocol));
}

std::unique_ptr<Backend> make_in_process_backend(const ProtocolConfig& protocol, Config config) {
  sim::parse_protocol(protocol.protocol);  // throws for an unknown protocol before any work
  if (protocol.executor != "gripper" && protocol.executor != "arm") {
    throw ConfigError("unknown executor '" + protocol.executor + "' (gripper or arm)");
  }
  return std::make_unique<InProcessBackend>(protocol, std::move(config));
}

ProtocolReport run_protocol(Backend& backend, const ProtocolConfig& p,
                            const std::function<void(int, int, const ProtocolReport&)>& progress,
                            const std::function<void(const AttemptView&)>& on_attempt) {
  ProtocolReport report;
  report.config = p;
  const int limit = p.failure_limit();
  for (int k = 0; k < p.scenes && !shutdown_requested(); ++k) {
    const Backend::Scene scene = backend.load_scene(k);
    Tally& group = report.per_furniture[scene.kind];
    const int objects = static_cast<int>(scene.shapes.size());
    report.objects += objects;
    group.objects += objects;
    int left = objects, failures = 0;
    while (left > 0 && failures < limit && !shutdown_requested()) {
      Attempt a;
      a.scene = k;
      a.kind = scene.kind;
      Backend::Observation o = backend.observe();
      a.proposals = o.proposals;
      a.proposer_ms = o.proposer_ms;
      a.planner_ms = o.planner_ms;
      a.arm_planned = o.arm_planned;
      a.arm_reachable = o.arm_reachable;
      a.arm_turned = o.chosen_turned;
      a.views = o.views;
      a.arm_flipped = o.chosen_flipped;
      if (o.chosen < 0) {
        a.outcome = o.failure;
        a.detail = o.failure_detail;
        ++failures;
      } else {
        const GraspProposal& g = o.grasps[static_cast<std::size_t>(o.chosen)];
        // Which object the grasp was meant for: the one under its visible contact pixel.
        const bool on_image = g.u >= 0 && g.v >= 0 && g.u < o.mask.cols && g.v < o.mask.rows;
        const int target = on_image ? o.mask(g.v, g.u) : 0;
        const Backend::Execution e = backend.execute(g);
        a.outcome = e.outcome;
        a.object_id = e.object_id;
        a.trial_s = e.trial_s;
        a.detail = e.detail;
        a.force_evaluations = e.force_evaluations;
        const bool success = e.outcome == "success";
        if (success) {
          --left;
          failures = 0;
        } else {
          ++failures;
        }
        if (const auto it = scene.shapes.find(target); it != scene.shapes.end()) {
          auto& [tries, wins] = report.per_shape[it->second];
          ++tries;
          wins += success;
        }
      }
      const bool success = a.outcome == "success";
      for (Tally* t : {static_cast<Tally*>(&report), &group}) {
        ++t->attempts;
        t->successes += success;
        t->cleared += success;
      }
      ++report.outcomes[a.outcome];
      for (const auto& [why, n] : o.rejections) report.rejections[why] += n;
      report.backed_off += o.backed_off;
      report.turned += o.turned;
      report.through_unseen += o.through_unseen;
      report.log.push_back(a);
      if (on_attempt) on_attempt({report.log.back(), o.depth, o.T_world_camera, o.grasps});
    }
    if (shutdown_requested()) {  // SIGINT/SIGTERM: report what was measured, this scene included
      report.interrupted = true;
    }
    const int visible = backend.visible_objects();
    report.visible += visible;
    group.visible += visible;
    if (progress) progress(k + 1, p.scenes, report);
  }
  return report;
}

ProtocolReport run_in_process(const ProtocolConfig& protocol, Config config,
                              const std::function<void(int, int, const ProtocolReport&)>& progress,
                              const std::function<void(const AttemptView&)>& on_attempt) {
  auto backend = make_in_process_backend(protocol, std::move(config));
  ProtocolReport report = run_protocol(*backend, protocol, progress, on_attempt);
  report.backend = "in-process";
  return report;
}

nlohmann::json ProtocolReport::to_json() const {
  std::vector<double> proposer_ms, planner_ms, trial_s, trial_evaluations;
  double proposals = 0;
  int arm_planned = 0, arm_reachable = 0, arm_turned = 0, arm_flipped = 0, views = 0;
  for (const auto& a : log) {
    views += a.views;
    arm_planned += a.arm_planned;
    arm_reachable += a.arm_reachable;
    arm_turned += a.arm_turned;
    arm_flipped += a.arm_flipped;
    proposer_ms.push_back(a.proposer_ms);
    planner_ms.push_back(a.planner_ms);
    if (a.trial_s > 0) trial_s.push_back(a.trial_s);
    if (a.trial_s > 0 && a.force_evaluations >= 0) trial_evaluations.push_back(a.force_evaluations);
    proposals += a.proposals;
  }
  nlohmann::json attempts_log = nlohmann::json::array();
  for (const auto& a : log) {
    attempts_log.push_back({{"scene", a.scene}, {"kind", a.kind}, {"outcome", a.outcome}, {"detail", a.detail}});
  }
  nlohmann::json shapes = nlohmann::json::object();
  for (const auto& [shape, counts] : per_shape) shapes[shape] = {{"attempts", counts.first}, {"successes", counts.second}};
  const auto stats = [](const std::vector<double>& v, double scale) {
    return nlohmann::json{{"p50_ms", quantile(v, 0.5) * scale}, {"p99_ms", quantile(v, 0.99) * scale}};
  };
  nlohmann::json furniture = nlohmann::json::object();
  for (const auto& [kind, t] : per_furniture) {
    furniture[kind] = {{"attempts", t.attempts}, {"successes", t.successes}, {"objects", t.objects},
                       {"cleared", t.cleared},   {"visible", t.visible},     {"gsr", t.gsr()},
                       {"cr", t.cr()},           {"vcr", t.vcr()},           {"fitness", t.fitness()}};
  }
  const auto overruns = outcomes.find(sim::to_string(sim::TrialOutcome::Overrun));
  nlohmann::json trial = stats(trial_s, 1000.0);
  if (!trial_evaluations.empty()) {  // the trials' cost in force evaluations, where the backend knows it
    trial["force_evaluations_p50"] = quantile(trial_evaluations, 0.5);
    trial["force_evaluations_p99"] = quantile(trial_evaluations, 0.99);
  }
  return {{"protocol", config.protocol},
          {"backend", backend},
          {"executor", config.executor},
          {"arm", {{"planned", arm_planned},
                   {"reachable", arm_reachable},
                   {"reachable_share", arm_planned ? double(arm_reachable) / arm_planned : 0.0},
                   {"executed_turned", arm_turned},
                   {"executed_flipped", arm_flipped},
                   {"views_per_stance", config.views},
                   {"views_sent", views}}},
          {"interrupted", interrupted},
          {"proposer", config.proposer},
          {"objects_per_scene", config.objects},
          {"scenes", config.scenes},
          {"seed", config.seed},
          {"noise", config.noise},
          {"object_set", config.object_set.empty() ? std::string("procedural") : config.object_set},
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
          {"trial_overruns", overruns == outcomes.end() ? 0 : overruns->second},
          {"per_shape", shapes},
          {"per_furniture", furniture},
          {"planner_rejections", rejections},
          {"planner_backed_off", backed_off},
          {"planner_turned", turned},
          {"planner_through_unseen", through_unseen},
          {"max_consecutive_failures", config.failure_limit()},
          {"proposals_per_frame", log.empty() ? 0.0 : proposals / log.size()},
          {"log", attempts_log},
          {"latency", {{"proposer", stats(proposer_ms, 1.0)}, {"planner", stats(planner_ms, 1.0)},
                       {"trial", trial}}}};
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
  const std::string objects =
      r.config.protocol == "domestic" ? "objects Poisson(support area / 0.16 m²)" : fmt::format("n = {}", r.config.objects);
  md << fmt::format("# graspd benchmark: {} {}, proposer {}{}\n\n", r.config.protocol, objects, r.config.proposer,
                    r.config.executor == "arm" ? ", executed by the arm" : "");
  md << fmt::format("{} scenes, seed {}, sensor noise {}, next scene after {} consecutive failures, run {}.\n\n",
                    r.config.scenes, r.config.seed, r.config.noise ? "on" : "off", r.config.failure_limit(),
                    r.backend == "service" ? "through graspd and graspd-mockrobot over DDS" : "in-process");
  md << "| scenes | GSR | CR | VCR | fitness | attempts | successes | objects | ever visible |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  const auto metrics_row = [&](const std::string& name, const Tally& t) {
    md << fmt::format("| {} | {} | {} | {} | {:.3f} | {} | {} | {} | {} |\n", name, pct(t.gsr()), pct(t.cr()),
                      pct(t.vcr()), t.fitness(), t.attempts, t.successes, t.objects, t.visible);
  };
  metrics_row("all", r);
  if (r.config.protocol == "domestic") {
    for (const auto& [kind, t] : r.per_furniture) metrics_row(kind, t);
  }
  md << "\n";
  const auto j = r.to_json();
  if (r.config.executor == "arm") {
    md << fmt::format("Executed by the robot's arm along its planned trajectories; of the {} grasps whose arm motion "
                      "was planned, {} were reachable ({}). Of the grasps executed, {} were turned about their "
                      "closing axis from the proposer's orientation and {} taken flipped.\n\n",
                      j["arm"]["planned"].get<int>(), j["arm"]["reachable"].get<int>(),
                      pct(j["arm"]["reachable_share"].get<double>()), j["arm"]["executed_turned"].get<int>(),
                      j["arm"]["executed_flipped"].get<int>());
  }
  md << "## Outcomes of the attempts\n\n![outcomes](outcomes.png)\n\n| outcome | attempts |\n|---|---:|\n";
  for (const auto& [outcome, n] : r.outcomes) md << fmt::format("| {} | {} |\n", outcome, n);
  md << fmt::format("\nTrial overruns (the simulation ran out of its step budget; counted as failed attempts, not as a "
                    "grasp failure cause): {}.\n",
                    j["trial_overruns"].get<int>());
  md << "\n## Success per object shape (attempts whose contact was on that shape)\n\n| shape | attempts | successes | rate |\n|---|---:|---:|---:|\n";
  for (const auto& [shape, counts] : r.per_shape) {
    md << fmt::format("| {} | {} | {} | {} |\n", shape, counts.first, counts.second,
                      pct(counts.first ? double(counts.second) / counts.first : 0.0));
  }
  md << fmt::format("\n## Latency\n\nproposer p50 {:.1f} ms, p99 {:.1f} ms; planner p50 {:.1f} ms; grasp trial p50 {:.0f} ms, p99 {:.0f} ms.\n",
                    j["latency"]["proposer"]["p50_ms"].get<double>(), j["latency"]["proposer"]["p99_ms"].get<double>(),
                    j["latency"]["planner"]["p50_ms"].get<double>(), j["latency"]["trial"]["p50_ms"].get<double>(),
                    j["latency"]["trial"]["p99_ms"].get<double>());
  if (j["latency"]["trial"].contains("force_evaluations_p50")) {
    md << fmt::format("Grasp trial cost, independent of the machine's speed: force evaluations p50 {:.0f}, "
                      "p99 {:.0f}.\n",
                      j["latency"]["trial"]["force_evaluations_p50"].get<double>(),
                      j["latency"]["trial"]["force_evaluations_p99"].get<double>());
  }
  std::vector<const Attempt*> slowest;
  for (const auto& a : r.log) {
    if (a.trial_s > 0) slowest.push_back(&a);
  }
  std::sort(slowest.begin(), slowest.end(), [](const Attempt* a, const Attempt* b) { return a->trial_s > b->trial_s; });
  slowest.resize(std::min<std::size_t>(slowest.size(), 5));
  if (!slowest.empty()) {
    md << "\n## Slowest grasp trials\n\n| scene | outcome | trial [s] | detail |\n|---:|---|---:|---|\n";
    for (const Attempt* a : slowest) {
      md << fmt::format("| {} | {} | {:.2f} | {} |\n", a->scene, a->outcome, a->trial_s, a->detail);
    }
  }
  std::map<std::string, const Attempt*> example;
  for (const auto& a : r.log) {
    if (a.outcome != "success" && !a.detail.empty()) example.emplace(a.outcome, &a);
  }
  if (!example.empty()) {
    md << "\n## An example of each failure\n\n| outcome | scene | detail |\n|---|---:|---|\n";
    for (const auto& [outcome, a] : example) md << fmt::format("| {} | {} | {} |\n", outcome, a->scene, a->detail);
  }
  if (!overlays.empty()) {
    md << "\n## First attempts (proposals on the depth the proposer saw; best in green)\n\n";
    for (const auto& o : overlays) md << "![" << o << "](" << o << ")\n";
  }
}

}  // namespace graspd::bench
