#pragma once
/// @file
/// One tabletop scene as the benchmark protocols run it (thesis §4.4.1): a new camera on the
/// sphere around the workspace for every attempt, one (noisy) image per attempt, the grasped
/// object leaves the scene, and the scene ends when it is cleared or after too many consecutive
/// failures. The in-process benchmark and the mock robot both drive their scenes through this.

#include <random>
#include <set>

#include "graspd/common/config.hpp"
#include "graspd/sim/depth_camera.hpp"
#include "graspd/sim/grasp_trial.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::sim {

struct EpisodeConfig {
  int objects = 1;
  int max_consecutive_failures = 2;  ///< tabletop: 2 (thesis §4.4.1)
  bool noise = true;
  double camera_distance = 0.6;      ///< m
  double camera_phi_deg = 60;        ///< polar angle from the vertical
};

class TabletopEpisode {
 public:
  /// Scene `index` of a run with `seed`: the same for every proposer of that seed.
  TabletopEpisode(const EpisodeConfig& config, uint64_t seed, int index);

  /// Cleared, or too many failures in a row.
  bool done() const;
  /// A new camera pose and its rendered (and, if configured, noisy) frame.
  struct Frame {
    Eigen::Isometry3d T_world_camera;
    DepthImage image;
  };
  Frame next_frame();
  /// Executes a grasp in physics; a lifted object leaves the scene.
  TrialResult execute(const Eigen::Isometry3d& T_world_grasp, double width, const GripperConfig& gripper,
                      const TrialConfig& trial = {});
  /// An attempt that never reached physics (no proposal, no plan) counts as a failure.
  void record_failure() { ++failures_; }

  const TabletopScene& scene() const { return scene_; }
  uint64_t scene_seed() const { return scene_seed_; }
  int initial_objects() const { return initial_objects_; }
  /// Ids of the objects seen in any frame so far (for VCR).
  const std::set<int>& ever_visible() const { return visible_; }

 private:
  EpisodeConfig config_;
  uint64_t scene_seed_;
  TabletopScene scene_;
  RayCastScene ray_cast_;
  std::mt19937_64 rng_;
  int initial_objects_ = 0;
  int failures_ = 0;
  std::set<int> visible_;
};

}  // namespace graspd::sim
