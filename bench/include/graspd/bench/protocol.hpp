#pragma once
/// @file
/// The thesis's benchmark protocols run in-process (thesis §4.4.1, DESIGN.md): the same perception,
/// inference and planner libraries the service runs, the simulated camera and Simbody grasp trials.
/// Identical scenes for every proposer of one seed.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include <opencv2/core.hpp>

#include "graspd/common/config.hpp"
#include "graspd/common/grasp.hpp"

namespace graspd::bench {

struct ProtocolConfig {
  std::string protocol = "tabletop";
  int objects = 1;                 ///< per scene
  int scenes = 10;
  uint64_t seed = 1;
  std::string proposer = "analytic";
  int max_consecutive_failures = 2;  ///< tabletop: next scene after 2 (thesis §4.4.1)
  bool noise = true;                 ///< the thesis adds sensor noise to every image
  double camera_distance = 0.6;      ///< m
  double camera_phi_deg = 60;        ///< polar angle from the vertical
};

/// One grasp attempt.
struct Attempt {
  int scene = 0;
  std::string outcome;  ///< "success", "approach collides", ..., "no plan", "no proposal"
  int object_id = -1;
  int proposals = 0;    ///< from the proposer, before the planner
  double proposer_ms = 0, planner_ms = 0, trial_s = 0;
};

struct ProtocolReport {
  ProtocolConfig config;
  int attempts = 0, successes = 0, objects = 0, cleared = 0, visible = 0;
  std::map<std::string, int> outcomes;
  std::vector<Attempt> log;
  std::map<std::string, std::pair<int, int>> per_shape;  ///< shape -> (attempts on it, successes)

  double gsr() const { return attempts ? double(successes) / attempts : 0.0; }
  double cr() const { return objects ? double(cleared) / objects : 0.0; }
  double vcr() const { return visible ? double(cleared) / visible : 0.0; }
  double fitness() const { return 0.5 * (gsr() + vcr()); }
  /// JSON with keys gsr, cr, vcr, fitness, attempts, failure causes, latency percentiles.
  nlohmann::json to_json() const;
};

/// What an attempt saw and proposed (for overlays in the report).
struct AttemptView {
  const Attempt& attempt;
  const cv::Mat1f& depth;                      ///< metres, as sent to the proposer
  const Eigen::Isometry3d& T_world_camera;
  const std::vector<GraspProposal>& grasps;    ///< the proposer's, best first
};

/// Runs the protocol; `progress(done_scenes, total_scenes)` is called after each scene and
/// `on_attempt` after each attempt.
ProtocolReport run_in_process(const ProtocolConfig& protocol, Config config,
                              const std::function<void(int, int, const ProtocolReport&)>& progress = {},
                              const std::function<void(const AttemptView&)>& on_attempt = {});

/// Writes `dir/report.md` with the metrics, the failure causes (and `dir/outcomes.png`, a bar
/// chart of them) and the per-shape success; `overlays` are image file names in `dir` to show.
void write_markdown_report(const ProtocolReport& report, const std::string& dir, const std::vector<std::string>& overlays);

}  // namespace graspd::bench
