#pragma once
/// @file
/// The thesis's benchmark protocols (thesis §4.4.1, §5.4) on simulated scenes with
/// Simbody grasp trials, run in-process (the libraries the service runs) or through the live
/// service and the mock robot (live.hpp). Identical scenes for every proposer of one seed.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include <opencv2/core.hpp>

#include "graspd/common/grasp.hpp"
#include "graspd/config/config.hpp"

namespace graspd::sim {
struct EpisodeConfig;
}

namespace graspd::bench {

struct ProtocolConfig {
  std::string protocol = "tabletop";  ///< "tabletop" or "domestic"
  int objects = 1;                    ///< tabletop: per scene (domestic: Poisson of the support area)
  int scenes = 10;
  uint64_t seed = 1;
  std::string proposer = "analytic";
  int max_consecutive_failures = 0;   ///< next scene after this many; 0 = the thesis's (tabletop 2, domestic 5)
  bool noise = true;                  ///< the thesis adds sensor noise to every image
  double camera_distance = 0.6;       ///< m, tabletop
  double camera_phi_deg = 60;         ///< tabletop: polar angle from the vertical
  std::string object_set;             ///< folder of meshes the objects come from; empty: procedural
  std::string object_scaling = "none";  ///< for object_set: none, gripper_fit or width_range
  /// What executes the grasps: "gripper", the thesis's free-flying gripper, or "arm", the robot of
  /// planner.arm.robot (arm planning switched on) standing at the table or the furniture
  /// where the protocol's camera would have been (sim::robot_stance), its head camera looking at the
  /// workspace or the support, following the planned trajectory of the best reachable grasp
  /// (sim::ArmExecutor). Through the service graspd must plan the arm (planner.arm.enabled).
  std::string executor = "gripper";
  double base_radius = 0.27;     ///< m, the robot's base (executor "arm")
  double base_clearance = 0.05;  ///< m it keeps from the table or the furniture (executor "arm")
  /// Executor "arm": wherever the robot comes to stand, it first turns its head over the
  /// workspace in this many views (sim::looked_around_targets) and graspd keeps what they saw
  /// (perception.map kept, one stream) before the frame of the attempt; the map is started afresh
  /// when the robot stands somewhere else. 0: one frame per attempt, in its own map (the thesis).
  int views = 3;

  /// The failure limit in force (max_consecutive_failures, or the protocol's default).
  int failure_limit() const;
};

/// The simulation's episode settings of a protocol (the object set loaded once).
sim::EpisodeConfig episode_config(const ProtocolConfig& p);

/// One grasp attempt.
struct Attempt {
  int scene = 0;
  std::string kind;     ///< the scene's furniture ("tabletop", "table", "shelf", ...)
  std::string outcome;  ///< "success", "approach collides", ..., "no plan", "no proposal"
  int object_id = -1;
  int proposals = 0;    ///< grasps proposed, before the planner
  double proposer_ms = 0, planner_ms = 0, trial_s = 0;
  std::string detail;   ///< the trial's explanation of its outcome (empty without a trial)
  int force_evaluations = -1;  ///< the trial's simulation cost (sim::TrialResult); -1 where unknown
  int arm_planned = 0, arm_reachable = 0;  ///< executor "arm": grasps whose arm motion was planned, and reachable
  bool arm_turned = false, arm_flipped = false;  ///< executor "arm": the grasp executed was turned, flipped
  int views = 0;  ///< executor "arm": frames the head looked around in and sent before this attempt's
};

/// Counts of one group of scenes (all of them, or one furniture type).
struct Tally {
  int attempts = 0, successes = 0, objects = 0, cleared = 0, visible = 0;
  double gsr() const { return attempts ? double(successes) / attempts : 0.0; }
  double cr() const { return objects ? double(cleared) / objects : 0.0; }
  double vcr() const { return visible ? double(cleared) / visible : 0.0; }
  double fitness() const { return 0.5 * (gsr() + vcr()); }
};

struct ProtocolReport : Tally {
  ProtocolConfig config;
  std::string backend;  ///< "in-process" or "service"
  bool interrupted = false;  ///< stopped early by SIGINT/SIGTERM: the counts cover the scenes run
  std::map<std::string, int> outcomes;
  std::vector<Attempt> log;
  std::map<std::string, std::pair<int, int>> per_shape;  ///< shape -> (attempts on it, successes)
  std::map<std::string, Tally> per_furniture;           ///< furniture type -> its scenes' counts
  std::map<std::string, int> rejections;                ///< planner check -> grasps it rejected (in-process)
  int backed_off = 0;                                   ///< grasps the planner took back along their approach (in-process)
  int turned = 0;                                       ///< grasps the planner took turned about their closing axis (in-process)
  int through_unseen = 0;                               ///< clear grasps approaching through unseen space (in-process)

  /// JSON with keys gsr, cr, vcr, fitness, attempts, failure causes, per_furniture, latency percentiles,
  /// and log (every attempt's scene, kind, outcome and detail).
  nlohmann::json to_json() const;
};

/// What an attempt saw and proposed (for overlays in the report).
struct AttemptView {
  const Attempt& attempt;
  const cv::Mat1f& depth;                      ///< metres, as sent to the proposer
  const Eigen::Isometry3d& T_world_camera;
  const std::vector<GraspProposal>& grasps;    ///< best first
};

/// Where a protocol's attempts run: in this process, or through graspd and the mock robot. A
/// backend holds the world (scenes, camera, physics) and the grasp planner; the protocol's rules
/// (failure limit, metrics) live in run_protocol.
class Backend {
 public:
  virtual ~Backend() = default;
  struct Scene {
    std::string kind;                   ///< "tabletop" or the furniture type
    std::map<int, std::string> shapes;  ///< object id -> shape
  };
  /// Starts scene `index` of the run (the same scene for every backend and proposer of a seed).
  virtual Scene load_scene(int index) = 0;
  struct Observation {
    cv::Mat1f depth;                    ///< metres, as the planner received it
    cv::Mat1w mask;                     ///< ground truth: instance id per pixel
    Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
    std::vector<GraspProposal> grasps;  ///< best first
    int chosen = -1;                    ///< index of the grasp to execute; -1 none
    std::string failure;                ///< without a grasp: "no proposal", "no plan" or "unreachable"
    std::string failure_detail;         ///< why, where the backend knows (the best grasp's arm plan)
    std::map<std::string, int> rejections;  ///< the planner's reasons for rejected grasps (in-process only)
    int backed_off = 0;                     ///< grasps the planner took back along their approach (in-process only)
    int turned = 0;                         ///< grasps the planner took turned about their closing axis (in-process only)
    int through_unseen = 0;                 ///< clear grasps approaching through unseen space (in-process only)
    int proposals = 0;
    double proposer_ms = 0, planner_ms = 0;
    int arm_planned = 0, arm_reachable = 0;  ///< with an arm: grasps planned, and those reachable
    /// With an arm: the grasp to execute is the proposer's turned about its closing axis, and the
    /// arm takes it flipped (planner::GraspChoice).
    bool chosen_turned = false, chosen_flipped = false;
    int views = 0;  ///< frames sent while looking around before this one (ProtocolConfig::views)
  };
  /// A new camera view of the current scene and the planner's answer to it.
  virtual Observation observe() = 0;
  struct Execution {
    std::string outcome;  ///< "success", "approach collides", "failed to grasp", ...
    int object_id = -1;   ///< the lifted object
    double trial_s = 0;
    std::string detail;
    /// The simulation's force evaluations (sim::TrialResult::force_evaluations); -1 where the
    /// backend does not know them (the live backend: the mock robot does not send them).
    int force_evaluations = -1;
  };
  /// Executes a grasp in the current scene; a lifted object leaves it.
  virtual Execution execute(const GraspProposal& grasp) = 0;
  /// Objects of the current scene seen in any of its frames so far.
  virtual int visible_objects() = 0;
};

/// The perception, inference and planner libraries the service runs, on sim::Episode scenes.
std::unique_ptr<Backend> make_in_process_backend(const ProtocolConfig& protocol, Config config);

/// Runs the protocol on a backend; `progress(done_scenes, total_scenes, report)` is called after
/// each scene and `on_attempt` after each attempt. Stops after the current attempt on SIGINT or
/// SIGTERM (runtime.hpp), with report.interrupted set.
ProtocolReport run_protocol(Backend& backend, const ProtocolConfig& protocol,
                            const std::function<void(int, int, const ProtocolReport&)>& progress = {},
                            const std::function<void(const AttemptView&)>& on_attempt = {});

/// run_protocol on the in-process backend.
ProtocolReport run_in_process(const ProtocolConfig& protocol, Config config,
                              const std::function<void(int, int, const ProtocolReport&)>& progress = {},
                              const std::function<void(const AttemptView&)>& on_attempt = {});

/// Writes `dir/report.md` with the metrics, the failure causes (and `dir/outcomes.png`, a bar
/// chart of them) and the per-shape success; `overlays` are image file names in `dir` to show.
void write_markdown_report(const ProtocolReport& report, const std::string& dir, const std::vector<std::string>& overlays);

}  // namespace graspd::bench
