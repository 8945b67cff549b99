#pragma once
/// @file
/// The pipeline's workers, in its order, and the stages a result's timings name. The timing names
/// are the public wire's (GraspResult.timings[].stage, graspctl's JSON): clients read them, so they
/// are spelled here once and never renamed.

#include <array>
#include <optional>
#include <string_view>

namespace graspd {

/// A worker of the pipeline; a request moves through them in this order.
enum class Worker { Perception, Inference, Planner };

inline constexpr std::array<Worker, 3> kWorkers{Worker::Perception, Worker::Inference, Worker::Planner};

/// "perception", "inference", "planner": the worker's name in the configuration, the status and
/// its executable (graspd-<name>).
constexpr const char* to_string(Worker w) {
  switch (w) {
    case Worker::Perception: return "perception";
    case Worker::Inference: return "inference";
    case Worker::Planner: return "planner";
  }
  return "unknown";
}

/// The worker a name stands for; none for another name.
inline std::optional<Worker> parse_worker(std::string_view name) {
  for (Worker w : kWorkers) {
    if (name == to_string(w)) return w;
  }
  return std::nullopt;
}

/// A stage a result's timings report, in the order they are reported.
enum class Timing {
  Perception,    ///< validation, averaging, range clipping (graspd-perception)
  Inference,     ///< the proposer (graspd-inference)
  CollisionMap,  ///< the frame's own map, built beside inference
  SelfFilter,    ///< the robot's links cut out of the frame's map (with the arm)
  SceneMap,      ///< the frame ray-cast into its stream's kept map (perception.map kept)
  ArmPlanning,   ///< the arm's plans (planner.arm.enabled)
  Planner,       ///< the whole planner stage
  Total,         ///< "service_total": from the frame's arrival at the daemon to its result
};

constexpr const char* to_string(Timing t) {
  switch (t) {
    case Timing::Perception: return "perception";
    case Timing::Inference: return "inference";
    case Timing::CollisionMap: return "collision_map";
    case Timing::SelfFilter: return "self_filter";
    case Timing::SceneMap: return "scene_map";
    case Timing::ArmPlanning: return "arm_planning";
    case Timing::Planner: return "planner";
    case Timing::Total: return "service_total";
  }
  return "unknown";
}

}  // namespace graspd
