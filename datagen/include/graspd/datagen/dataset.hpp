#pragma once
/// @file
/// The GP-net+ training dataset generator (thesis alg. 5.1-5.3) on our scenes: scene `i` of a
/// dataset is a tabletop scene or, with DatasetConfig::domestic_share, a domestic one; its
/// objects' grasps are labelled against it (scene_labels.hpp), and each of its images is a new
/// camera, the clean render, the sensor noise, and the labels projected into it
/// (image_labels.hpp). Written in the format of dataset_format.hpp. Scene i depends on the seed
/// and i only, so scenes can be made in any order, on any number of threads, and a run that was
/// interrupted continues where it stopped with the same result.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspd/common/config.hpp"
#include "graspd/datagen/dataset_format.hpp"
#include "graspd/datagen/image_labels.hpp"
#include "graspd/datagen/scene_labels.hpp"
#include "graspd/sim/depth_noise.hpp"
#include "graspd/sim/objects.hpp"

namespace graspd::datagen {

struct DatasetConfig {
  uint64_t seed = 1;
  double domestic_share = 0.5;  ///< share of scenes on furniture (thesis ch. 5); the rest are tabletop
  int min_objects = 1, max_objects = 5;  ///< tabletop: objects per scene, uniform
  int images_per_scene = 16;             ///< cameras per scene
  /// Tabletop cameras on GP-net's sphere (thesis §4.3): d, phi (from the vertical) and theta uniform.
  double min_camera_distance = 0.4, max_camera_distance = 1.1, max_camera_phi_deg = 70;
  std::string object_set;                ///< a folder of meshes (ObjectCatalog::from_directory); "" = procedural
  /// procedural: with the kinds only training draws (ObjectCatalogConfig::training_shapes)
  bool training_shapes = true;
  sim::ObjectScaling object_scaling = sim::ObjectScaling::none;
  GripperConfig gripper;
  LabelConfig labels;
  ImageLabelConfig image;
  sim::DepthNoiseConfig noise;

  /// Problems with the values, empty when usable.
  std::vector<std::string> validate() const;
};

/// The config as the manifest records it, and back (missing keys keep their defaults): every value
/// a user can set. The noise model and the trial's physics are the defaults of the recorded commit.
nlohmann::json to_json(const DatasetConfig& config);
DatasetConfig dataset_config_from_json(const nlohmann::json& j);

/// What one scene came to.
struct SceneSummary {
  int index = 0;
  std::string kind;          ///< "tabletop" or the furniture ("table", "shelf", ...)
  int objects = 0;
  int grasps = 0, positive_grasps = 0;
  PhysicsAgreement physics;
  int images = 0;
  long positive_pixels = 0, negative_pixels = 0;
  /// s of wall time: making the scene (placing and settling the objects), sampling and checking
  /// the grasps, the physics trials, the images (render, noise, labels, files)
  double scene_s = 0, grasps_s = 0, physics_s = 0, images_s = 0;

  nlohmann::json to_json() const;
  static SceneSummary from_json(const nlohmann::json& j);
};

/// What scene `index` of a dataset is before it is made: its seed (the scene builders' and the
/// labels') and whether it is domestic.
struct ScenePlan {
  uint64_t seed = 0;
  bool domestic = false;
};
ScenePlan plan_scene(const DatasetConfig& config, int index);

/// Makes scene `index` of the dataset and writes it into its folder under `dir` (scene.json last).
/// `catalog` is the object set of config.object_set (nullptr: procedural, with
/// config.training_shapes). `stop`, when given, is
/// asked between the steps (the labels, each image): true leaves the scene unfinished (no
/// scene.json) and returns nullopt. Throws on a bad config or a write error.
std::optional<SceneSummary> generate_scene(const DatasetConfig& config, const sim::ObjectCatalog* catalog, int index,
                                           const std::string& dir, const std::function<bool()>& stop = {});

/// The labels of a stored image as project_labels() made them (for draw_labels()).
ImageLabels to_image_labels(const ImageRecord& record);

}  // namespace graspd::datagen
