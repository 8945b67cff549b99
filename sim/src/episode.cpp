#include "graspd/sim/episode.hpp"

#include <cmath>

#include "graspd/sim/depth_noise.hpp"

namespace graspd::sim {

TabletopEpisode::TabletopEpisode(const EpisodeConfig& config, uint64_t seed, int index)
    : config_(config),
      scene_seed_(seed * 1000003u + static_cast<uint64_t>(index)),
      scene_(make_tabletop_scene(config.objects, scene_seed_)),
      ray_cast_(scene_.ray_cast_scene()),
      rng_(scene_seed_ ^ 0x5bd1e995u),
      initial_objects_(static_cast<int>(scene_.objects.size())) {}

bool TabletopEpisode::done() const {
  return scene_.objects.empty() || failures_ >= config_.max_consecutive_failures;
}

TabletopEpisode::Frame TabletopEpisode::next_frame() {
  const PinholeCamera camera = thesis_camera();
  const double theta = std::uniform_real_distribution<double>(0, 2 * M_PI)(rng_);  // thesis: uniform
  Frame f;
  f.T_world_camera = camera_on_sphere(scene_.workspace_centre, config_.camera_distance,
                                      config_.camera_phi_deg * M_PI / 180, theta);
  f.image = ray_cast_.render(camera, f.T_world_camera);
  if (config_.noise) f.image.depth = add_depth_noise(f.image.depth, camera.fx, {}, rng_());
  for (int v = 0; v < f.image.mask.rows; ++v)
    for (int u = 0; u < f.image.mask.cols; ++u)
      if (f.image.mask(v, u) >= 2 && !std::isnan(f.image.depth(v, u))) visible_.insert(f.image.mask(v, u));
  return f;
}

TrialResult TabletopEpisode::execute(const Eigen::Isometry3d& T_world_grasp, double width, const GripperConfig& gripper,
                                     const TrialConfig& trial) {
  TrialResult r = run_grasp_trial(scene_, T_world_grasp, width, gripper, trial);
  if (r.outcome != TrialOutcome::Success) {
    ++failures_;
    return r;
  }
  failures_ = 0;
  for (auto it = scene_.objects.begin(); it != scene_.objects.end(); ++it) {
    if (it->id == r.object_id) {
      scene_.objects.erase(it);
      break;
    }
  }
  ray_cast_ = scene_.ray_cast_scene();
  return r;
}

}  // namespace graspd::sim
