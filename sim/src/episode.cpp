#include "graspd/sim/episode.hpp"

#include <cmath>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "graspd/sim/depth_noise.hpp"

namespace graspd::sim {

const char* to_string(Protocol protocol) { return protocol == Protocol::Domestic ? "domestic" : "tabletop"; }

Protocol parse_protocol(const std::string& name) {
  if (name == "tabletop") return Protocol::Tabletop;
  if (name == "domestic") return Protocol::Domestic;
  throw std::invalid_argument("unknown protocol '" + name + "' (tabletop or domestic)");
}

int default_max_failures(Protocol protocol) { return protocol == Protocol::Domestic ? 5 : 2; }

std::shared_ptr<const ObjectCatalog> load_object_set(const std::string& dir, ObjectScaling scaling) {
  if (dir.empty()) return nullptr;
  ObjectCatalogConfig config;
  config.scaling = scaling;
  auto catalog = std::make_shared<const ObjectCatalog>(ObjectCatalog::from_directory(dir, config));
  std::size_t as_written = 0, refused = 0;
  for (const ObjectSetEntry& e : catalog->report()) {
    if (!e.usable) {
      ++refused;
      spdlog::warn("object set {}: {} refused: {}", dir, e.name, e.note);
    } else if (!e.note.empty()) {
      spdlog::info("object set {}: {}: {}", dir, e.name, e.note);
    } else {
      ++as_written;
    }
  }
  spdlog::info("object set {}: {} objects ({} as written), {} refused", dir, catalog->names().size(), as_written,
               refused);
  return catalog;
}

Episode::Episode(const EpisodeConfig& config, uint64_t seed, int index)
    : config_(config), scene_seed_(seed * 1000003u + static_cast<uint64_t>(index)), rng_(scene_seed_ ^ 0x5bd1e995u) {
  PlacementOptions placement;
  placement.catalog = config.catalog.get();
  if (config.protocol == Protocol::Domestic) {
    domestic_ = make_domestic_scene(scene_seed_, placement);
    kind_ = domestic_.furniture.kind;
    ray_cast_ = domestic_.ray_cast_scene();
  } else {
    tabletop_ = make_tabletop_scene(config.objects, scene_seed_, placement);
    kind_ = "tabletop";
    ray_cast_ = tabletop_.ray_cast_scene();
  }
  initial_objects_ = static_cast<int>(objects().size());
}

const std::vector<SceneObject>& Episode::objects() const {
  return config_.protocol == Protocol::Domestic ? domestic_.objects : tabletop_.objects;
}

bool Episode::done() const { return objects().empty() || failures_ >= config_.max_consecutive_failures; }

Episode::View Episode::next_view() {
  if (config_.protocol == Protocol::Domestic) {
    // The robot looks at a support that still holds objects, chosen uniformly.
    std::vector<std::size_t> occupied(domestic_.support_of.begin(), domestic_.support_of.end());
    const std::size_t k = occupied[std::uniform_int_distribution<std::size_t>(0, occupied.size() - 1)(rng_)];
    const SupportSurface& support = domestic_.furniture.supports[k];
    return {robot_camera_pose(domestic_.furniture, support, rng_), support.centre};
  }
  const double theta = std::uniform_real_distribution<double>(0, 2 * M_PI)(rng_);  // thesis: uniform
  return {camera_on_sphere(tabletop_.workspace_centre, config_.camera_distance, config_.camera_phi_deg * M_PI / 180,
                           theta),
          tabletop_.workspace_centre};
}

Episode::Frame Episode::next_frame() { return render(next_view().T_world_camera); }

Episode::Frame Episode::render(const Eigen::Isometry3d& T_world_camera) {
  const PinholeCamera camera = thesis_camera();
  Frame f;
  f.T_world_camera = T_world_camera;
  f.image = ray_cast_.render(camera, f.T_world_camera);
  if (config_.noise) f.image.depth = add_depth_noise(f.image.depth, camera.fx, {}, rng_());
  for (int v = 0; v < f.image.mask.rows; ++v)
    for (int u = 0; u < f.image.mask.cols; ++u)
      if (f.image.mask(v, u) >= 2 && !std::isnan(f.image.depth(v, u))) visible_.insert(f.image.mask(v, u));
  return f;
}

TrialResult Episode::execute(const GraspExecutor& executor, const GraspCommand& command) {
  const TrialResult r = config_.protocol == Protocol::Domestic ? executor.execute(domestic_, command)
                                                               : executor.execute(tabletop_, command);
  if (r.outcome != TrialOutcome::Success) {
    ++failures_;
    return r;
  }
  failures_ = 0;
  remove_object(r.object_id);
  return r;
}

void Episode::remove_object(int id) {
  if (config_.protocol == Protocol::Domestic) {
    for (std::size_t i = 0; i < domestic_.objects.size(); ++i) {
      if (domestic_.objects[i].id != id) continue;
      domestic_.objects.erase(domestic_.objects.begin() + static_cast<std::ptrdiff_t>(i));
      domestic_.support_of.erase(domestic_.support_of.begin() + static_cast<std::ptrdiff_t>(i));
      break;
    }
    ray_cast_ = domestic_.ray_cast_scene();
    return;
  }
  for (auto it = tabletop_.objects.begin(); it != tabletop_.objects.end(); ++it) {
    if (it->id == id) {
      tabletop_.objects.erase(it);
      break;
    }
  }
  ray_cast_ = tabletop_.ray_cast_scene();
}

}  // namespace graspd::sim
