#pragma once
/// @file
/// One benchmark scene as the protocols run it (thesis §4.4.1, §5.4): a new camera for every
/// attempt (tabletop: on the sphere around the workspace; domestic: held by a robot standing at
/// the furniture), one (noisy) image per attempt, a grasped object leaves the scene, and the scene
/// ends when it is cleared or after too many consecutive failures. The in-process benchmark and
/// the mock robot both drive their scenes through this.

#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "graspd/common/config.hpp"
#include "graspd/sim/depth_camera.hpp"
#include "graspd/sim/executor.hpp"
#include "graspd/sim/grasp_trial.hpp"
#include "graspd/sim/objects.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::sim {

enum class Protocol { Tabletop, Domestic };

/// "tabletop" / "domestic"; parse_protocol throws std::invalid_argument for anything else.
const char* to_string(Protocol protocol);
Protocol parse_protocol(const std::string& name);

struct EpisodeConfig {
  Protocol protocol = Protocol::Tabletop;
  int objects = 1;                   ///< tabletop: objects per scene (domestic: Poisson of the support area)
  int max_consecutive_failures = 2;  ///< thesis: 2 for tabletop, 5 for domestic
  bool noise = true;
  double camera_distance = 0.6;      ///< m, tabletop camera sphere
  double camera_phi_deg = 60;        ///< tabletop: polar angle from the vertical
  /// Where the objects come from; null: the procedural set (ObjectCatalog::procedural()).
  std::shared_ptr<const ObjectCatalog> catalog;
};

/// The catalog of a benchmark's --object-set: a folder of meshes (ObjectCatalog::from_directory)
/// with a scaling rule, or the procedural set (null) for an empty path. Logs, once, one line per
/// object that needed repair or was refused (with the reason) and a summary; throws ConfigError
/// only when no object of the folder is usable.
std::shared_ptr<const ObjectCatalog> load_object_set(const std::string& dir, ObjectScaling scaling);

/// The thesis's consecutive-failure limit of a protocol (tabletop 2, domestic 5).
int default_max_failures(Protocol protocol);

class Episode {
 public:
  /// Scene `index` of a run with `seed`: the same for every proposer of that seed.
  Episode(const EpisodeConfig& config, uint64_t seed, int index);

  /// Cleared, or too many failures in a row.
  bool done() const;
  /// A new camera pose and its rendered (and, if configured, noisy) frame: render(next_view()).
  struct Frame {
    Eigen::Isometry3d T_world_camera;
    DepthImage image;
  };
  Frame next_frame();
  /// Where the protocol's next camera stands and what it looks at: tabletop, a pose on the sphere
  /// around the workspace centre; domestic, a robot's camera in front of a support that still holds
  /// objects (chosen uniformly), looking at a point near it. `target` is the workspace centre or
  /// that support's centre (where a robot's own camera would look).
  struct View {
    Eigen::Isometry3d T_world_camera;
    Eigen::Vector3d target;
  };
  View next_view();
  /// The frame a camera at T_world_camera sees (noisy if configured); the objects it shows count
  /// as seen.
  Frame render(const Eigen::Isometry3d& T_world_camera);
  /// Executes a grasp with `executor`; a lifted object leaves the scene.
  TrialResult execute(const GraspExecutor& executor, const GraspCommand& command);
  /// An attempt that never reached physics (no proposal, no plan) counts as a failure.
  void record_failure() { ++failures_; }

  /// The objects still in the scene.
  const std::vector<SceneObject>& objects() const;
  /// "tabletop", or the furniture of a domestic scene ("table", "round_table", "shelf", "sideboard").
  const std::string& kind() const { return kind_; }
  uint64_t scene_seed() const { return scene_seed_; }
  int initial_objects() const { return initial_objects_; }
  /// Ids of the objects seen in any frame so far (for VCR).
  const std::set<int>& ever_visible() const { return visible_; }
  const TabletopScene& tabletop() const { return tabletop_; }
  const DomesticScene& domestic() const { return domestic_; }

 private:
  void remove_object(int id);

  EpisodeConfig config_;
  uint64_t scene_seed_;
  TabletopScene tabletop_;  ///< the scene of a tabletop episode (empty otherwise)
  DomesticScene domestic_;  ///< the scene of a domestic episode (empty otherwise)
  std::string kind_;
  RayCastScene ray_cast_;
  std::mt19937_64 rng_;
  int initial_objects_ = 0;
  int failures_ = 0;
  std::set<int> visible_;
};

}  // namespace graspd::sim
