// graspd-mockrobot: a simulated robot that closes the loop through graspd. It holds a generated
// scene, renders its depth camera (with the thesis's sensor noise), sends each frame to graspd
// over DDS, executes the best grasp it gets back in Simbody physics, reports the outcome, and
// repeats until the scene is cleared or it gives up. With --executor arm it is the robot of
// planner.arm.robot: it stands at the table or the furniture, looks around with its head camera
// wherever it comes to stand (--views, on one stream that graspd keeps a map of), sends its joint
// state, and its arm follows the trajectory graspd planned for the best reachable grasp.
// With --serve it is the simulated world of a benchmark instead (mock_world.hpp): scenes, frames
// and grasps on request over DDS.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>
#include <octomap/OcTree.h>
#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "graspd/client/client.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/config/config.hpp"
#include "graspd/formats/files.hpp"
#include "graspd/formats/overlay.hpp"
#include "graspd/sim/arm_executor.hpp"
#include "graspd/sim/episode.hpp"
#include "graspd/sim/head_views.hpp"
#include "mock_world.hpp"

namespace {

using graspd::sim::kHeadStream;

graspd::kinematics::JointTrajectory to_trajectory(const graspd::formats::TrajectoryInfo& t) {
  graspd::kinematics::JointTrajectory out;
  out.joint_names = t.joint_names;
  for (const auto& p : t.points) {
    graspd::kinematics::TrajectoryPoint point;
    point.time = p.time;
    point.position =
        Eigen::Map<const Eigen::VectorXd>(p.positions.data(), static_cast<Eigen::Index>(p.positions.size()));
    point.velocity =
        Eigen::Map<const Eigen::VectorXd>(p.velocities.data(), static_cast<Eigen::Index>(p.velocities.size()));
    out.points.push_back(std::move(point));
  }
  return out;
}

/// What graspd-mockrobot was told on its command line.
struct Options {
  graspd::CommonOptions common;
  int objects = 5, scenes = 1, max_failures = 0;
  std::string protocol = "tabletop", object_set, object_scaling = "none";
  bool serve = false;
  uint64_t seed = 1;
  bool no_noise = false;
  double timeout = 30;
  std::string overlay_dir, executor = "gripper";
  int views = 3;
};

void add_options(CLI::App& app, Options& o) {
  graspd::add_common_options(app, o.common);
  app.add_option("--objects", o.objects, "objects per tabletop scene")->check(CLI::Range(1, 20));
  app.add_option("--scenes", o.scenes, "scenes, one after the other")->check(CLI::PositiveNumber);
  app.add_option("--seed", o.seed, "scenes, cameras and noise are deterministic per seed");
  app.add_option("--protocol", o.protocol, "tabletop (objects on a table) or domestic (tables, shelves, sideboards)")
      ->check(CLI::IsMember({"tabletop", "domestic"}));
  app.add_option("--max-failures", o.max_failures,
                 "next scene after this many consecutive failures (default: the thesis's 2 tabletop, 5 domestic)");
  app.add_option("--object-set", o.object_set,
                 "draw the objects from this folder of meshes (a mesh file, or a folder with its mesh or a URDF "
                 "naming its collision and visual meshes, per object); default: the procedural shapes")
      ->check(CLI::ExistingDirectory);
  app.add_option("--object-scaling", o.object_scaling, "for --object-set: none, gripper_fit or width_range")
      ->check(CLI::IsMember({"none", "gripper_fit", "width_range"}));
  app.add_flag("--serve", o.serve,
               "serve scenes, frames and grasp execution to a benchmark over DDS (graspd/v1/sim/*)");
  app.add_option("--timeout", o.timeout, "seconds to wait for graspd and for each result");
  app.add_option("--overlay-dir", o.overlay_dir, "write each frame's grasps as an overlay PNG here");
  app.add_flag("--no-noise", o.no_noise, "exact depth instead of the structured-light noise model");
  app.add_option("--executor", o.executor,
                 "gripper: the thesis's free-flying gripper, its camera on the protocol's sphere; arm: the robot of "
                 "planner.arm.robot at the table or furniture, its head camera, its arm following the trajectory "
                 "graspd plans (start graspd with planner.arm.enabled: true)")
      ->check(CLI::IsMember({"gripper", "arm"}));
  app.add_option("--views", o.views,
                 "with --executor arm: wherever the robot comes to stand, its head first looks over the workspace "
                 "in this many views, sent on stream 'head' for graspd to keep (start graspd with perception.map: "
                 "kept); then each attempt's frame on the same stream. 0: one frame per attempt, no stream")
      ->check(CLI::Range(0, 12));
}

/// The robot closing the loop through graspd: scene after scene, a frame to graspd for every
/// attempt, the best grasp of its answer executed in physics, the outcome printed.
class ClosedLoop {
 public:
  ClosedLoop(const Options& o, const graspd::Config& config)
      : o_(o),
        timeout_(o.timeout),
        arm_(o.executor == "arm" ? std::optional(graspd::sim::arm_executor(config)) : std::nullopt),
        gripper_(config.gripper),
        client_(o.common.domain_id, config.dds_xml(), o.common.service),
        looks_(arm_ && o.views > 0),
        stream_(graspd::mockrobot::head_stream(client_, timeout_)) {
    auto ready = client_.wait_ready(timeout_);
    if (!ready) throw std::runtime_error(ready.error());
    if (!o.overlay_dir.empty()) std::filesystem::create_directories(o.overlay_dir);
    episode_.protocol = graspd::sim::parse_protocol(o.protocol);
    episode_.objects = o.objects;
    episode_.catalog = graspd::sim::load_object_set(o.object_set, graspd::sim::parse_object_scaling(o.object_scaling));
    episode_.max_consecutive_failures =
        o.max_failures > 0 ? o.max_failures : graspd::sim::default_max_failures(episode_.protocol);
    episode_.noise = !o.no_noise;
    if (looks_) {
      // Whether graspd keeps what the head sees; it answers the views either way.
      auto status = client_.map(graspd::formats::MapAction::Status, "", timeout_);
      if (status && status->mode != "kept") {
        spdlog::warn("graspd keeps no map (perception.map: {}): the head's views are answered but not kept; start it "
                     "with perception.map: kept, or pass --views 0",
                     status->mode);
      }
    }
    // Standing somewhere new: graspd's map of the old place is cleared, and the head looks around.
    if (arm_) head_.emplace(*arm_, looks_ ? o.views : 0);
  }

  void run() {
    for (int k = 0; k < o_.scenes && !graspd::shutdown_requested(); ++k) {
      graspd::sim::Episode episode(episode_, o_.seed, k);
      total_ += episode.initial_objects();
      std::string shapes;
      for (const auto& obj : episode.objects()) shapes += fmt::format(" {}={}", obj.id, obj.shape);
      std::cout << fmt::format("scene {} (seed {}, {}): {} objects:{}\n", k + 1, episode.scene_seed(), episode.kind(),
                               episode.initial_objects(), shapes);
      if (head_) head_->forget();
      while (!episode.done() && !graspd::shutdown_requested()) attempt(episode, k);
    }
    const int cleared = successes_;
    std::cout << fmt::format("done: {} attempts, {} successes (GSR {:.1f}%), {} of {} objects cleared (CR {:.1f}%)\n",
                             attempts_, successes_, attempts_ ? 100.0 * successes_ / attempts_ : 0.0, cleared, total_,
                             total_ ? 100.0 * cleared / total_ : 0.0);
  }

 private:
  /// Where the robot stands and what its camera sees for the next attempt.
  std::pair<graspd::sim::RobotStance, graspd::sim::Episode::Frame> look(graspd::sim::Episode& episode) {
    if (!arm_) return {graspd::sim::RobotStance{}, episode.next_frame()};  // the free gripper's world is the base
    const auto names = arm_->robot().chain.joint_names();
    const Eigen::VectorXd& home = arm_->robot().home;  // the arm returns home after every attempt
    client_.send_joint_state(names, std::vector<double>(home.data(), home.data() + home.size()));
    graspd::sim::RobotHead::Attempt a = head_->next(episode, episode.next_view(), stream_);
    if (a.views_sent > 0) std::cout << fmt::format("  looked around: {} of {} views sent\n", a.views_sent, o_.views);
    if (a.head_turns > 0 || a.stepped_back > 0) {
      std::cout << fmt::format("  the head camera measured nothing: head turned {} times, {:.2f} m farther back\n",
                               a.head_turns, a.stepped_back);
    }
    return {a.stance, std::move(a.frame)};
  }

  void attempt(graspd::sim::Episode& episode, int scene) {
    const auto [stance, frame] = look(episode);
    const graspd::formats::DepthRequest req = graspd::mockrobot::frame_request(frame, stance.T_world_base, looks_);
    auto result = client_.request(req, timeout_);
    if (!result) throw std::runtime_error(result.error());
    if (arm_ && result->ok && !result->arm) {
      throw graspd::ConfigError("graspd planned no arm motion: start it with planner.arm.enabled: true");
    }
    ++attempts_;
    std::string outcome;
    // The best collision-free grasp (with planner.publish_colliding the rejected ones follow it);
    // with an arm, the best reachable one (reachable grasps come first).
    auto best = std::find_if(result->grasps.begin(), result->grasps.end(),
                             [](const graspd::GraspProposal& g) { return g.collision_free; });
    std::optional<graspd::sim::ArmMotion> motion;
    if (arm_ && result->ok) {
      const auto& plans = result->arm->plans;
      const auto plan = std::find_if(plans.begin(), plans.end(), [](const auto& a) { return a.reachable(); });
      best = result->grasps.end();
      if (plan != plans.end() && plan->grasp < result->grasps.size()) {
        best = result->grasps.begin() + plan->grasp;
        motion = graspd::sim::ArmMotion{stance.T_world_base, to_trajectory(plan->to_pregrasp),
                                        to_trajectory(plan->approach), to_trajectory(plan->lift)};
      }
      const auto reachable = std::count_if(plans.begin(), plans.end(), [](const auto& a) { return a.reachable(); });
      std::cout << fmt::format("  attempt {}: {} of {} grasps planned are reachable\n", attempts_, reachable,
                               plans.size());
    }
    if (!result->ok || best == result->grasps.end()) {
      outcome = !result->ok                                          ? "error: " + result->message
                : result->grasps.empty()                             ? "no proposal"
                : arm_ && result->arm && !result->arm->plans.empty() ? "unreachable"
                                                                     : "no plan";
      if (outcome == "unreachable") {
        const auto& first = result->arm->plans.front();
        outcome += " (best planned grasp: " + first.status + ": " + first.reason + ")";
      }
      episode.record_failure();
    } else {
      outcome = execute(episode, *best, stance, motion ? &*motion : nullptr, result->grasps.size());
    }
    if (!o_.overlay_dir.empty()) write_overlay(req, *result, scene);
    std::cout << fmt::format("  attempt {}: {}\n", attempts_, outcome) << std::flush;
  }

  std::string execute(graspd::sim::Episode& episode, const graspd::GraspProposal& g,
                      const graspd::sim::RobotStance& stance, const graspd::sim::ArmMotion* motion, size_t grasps) {
    const Eigen::Vector3d p = g.T_base_grasp.translation();
    std::cout << fmt::format("  attempt {}: {} grasps, best at [{:.3f} {:.3f} {:.3f}] width {:.1f} mm conf {:.2f}\n",
                             attempts_, grasps, p.x(), p.y(), p.z(), 1000 * g.width, g.confidence);
    std::map<int, std::string> shape_of;
    for (const auto& o : episode.objects()) shape_of[o.id] = o.shape;
    const graspd::sim::GraspCommand command{stance.T_world_base * g.T_base_grasp, g.width, motion};
    const auto trial = arm_ ? episode.execute(*arm_, command) : episode.execute(gripper_, command);
    std::string outcome = graspd::sim::to_string(trial.outcome);
    if (trial.outcome == graspd::sim::TrialOutcome::Success) {
      ++successes_;
      outcome += fmt::format(" (object {} {} lifted)", trial.object_id, shape_of[trial.object_id]);
    } else if (arm_) {
      outcome += ": " + trial.detail;
    }
    return outcome;
  }

  /// Looking around, the frame was planned in graspd's map of the stream: the overlay shows what it
  /// knew around each grasp.
  void write_overlay(const graspd::formats::DepthRequest& req, const graspd::formats::Result& result, int scene) {
    std::unique_ptr<octomap::OcTree> map;
    if (looks_ && result.ok) {
      auto saved = client_.saved_map(kHeadStream, timeout_);
      if (saved) map = std::move(*saved);
    }
    cv::imwrite(fmt::format("{}/scene{}_attempt{}.png", o_.overlay_dir, scene + 1, attempts_),
                map ? graspd::formats::draw_overlay(req.depth, req.camera, result, *map)
                    : graspd::formats::draw_overlay(req.depth, req.camera, result));
  }

  const Options& o_;
  const std::chrono::duration<double> timeout_;
  const std::optional<graspd::sim::ArmExecutor> arm_;
  const graspd::sim::FreeFlyingGripper gripper_;
  graspd::client::Client client_;
  const bool looks_;
  const graspd::sim::HeadStream stream_;
  graspd::sim::EpisodeConfig episode_;
  std::optional<graspd::sim::RobotHead> head_;
  int attempts_ = 0, successes_ = 0, total_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graspd-mockrobot: a simulated robot (Simbody gripper, simulated depth camera) that sends\n"
               "frames to a running graspd, executes the best grasp of each result and reports the outcome.\n"
               "With --serve it waits for a benchmark (graspd-bench run) to drive it over DDS instead."};
  Options o;
  add_options(app, o);
  CLI11_PARSE(app, argc, argv);
  graspd::setup_logging("mockrobot", o.common.log_level);
  graspd::install_shutdown_handlers();
  try {
    const graspd::Config config = graspd::load_config(o.common.config_file);
    if (o.serve && o.executor == "arm") {
      throw graspd::ConfigError("with --serve the benchmark chooses the executor (graspd-bench run --executor arm)");
    }
    if (o.serve) return graspd::mockrobot::serve_world(o.common.domain_id, o.common.service, config, o.timeout);
    ClosedLoop(o, config).run();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
