#pragma once
/// @file
/// The on-disk format of a GP-net+ training dataset (docs/dataset.md), read and written here and
/// nowhere else: the generator writes it, the trainer, `graspd-datagen show` and `info` read it.
/// Without DDS and without the simulation, so the trainer links only this.
///
///     DIR/manifest.json                    format, generator config, seed, commit, camera
///     DIR/scenes/000042/scene.json         the scene (kind, objects, label counts), its images' poses;
///                                          written last: a scene without it is not finished
///     DIR/scenes/000042/03_depth.png       image 3's noisy depth, uint16 millimetres, 0 = no reading
///     DIR/scenes/000042/03_labels.png      uint8 per pixel: 0 unlabelled, 1 negative, 2 positive
///     DIR/scenes/000042/03_positives.f32   per positive pixel a 56-byte record (PositivePixel,
///                                          little-endian): where it is, the labelled grasp, and
///                                          the grasp's clear turns about its closing axis

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <tl/expected.hpp>

#include "graspd/common/geometry.hpp"

namespace graspd::datagen {

inline constexpr const char* kDatasetFormat = "graspd-dataset";
inline constexpr int kDatasetFormatVersion = 2;

struct Manifest {
  nlohmann::json generator;  ///< the generator's configuration (DatasetConfig as JSON), the seed in it
  std::string commit;        ///< the source commit that generated it (git describe --dirty)
  std::vector<std::string> resumed_by;  ///< commits that continued it, when not the first
  PinholeCamera camera;
  int scenes = 0;            ///< scenes asked for (done: those with scene.json)
};

/// Writes DIR/manifest.json (creating DIR); atomic (a temporary file renamed).
tl::expected<void, std::string> write_manifest(const std::string& dir, const Manifest& manifest);
/// Reads DIR/manifest.json; an error names the file and what is wrong with it.
tl::expected<Manifest, std::string> read_manifest(const std::string& dir);

/// One positive pixel: where the grasp's visible contact is, the grasp there, and the other
/// orientations of the same grasp that were found clear.
struct PositivePixel {
  float u = 0, v = 0;
  /// The label: the grasp's orientation in the camera frame (x from the visible contact to the
  /// other, z the approach), the clear one whose approach is nearest the optical axis.
  float qw = 1, qx = 0, qy = 0, qz = 0;
  float width = 0;    ///< m, between the contacts
  float quality = 0;  ///< robust force closure
  /// The grasp turned about its closing axis: turn j is turn0 * Rx(2 pi j / turns) (camera frame,
  /// the same x as the label), and bit j of clear_turns says it is clear of the scene. The label
  /// is one of them.
  float turn0_w = 1, turn0_x = 0, turn0_y = 0, turn0_z = 0;
  uint32_t clear_turns = 0;
  uint32_t turns = 0;
};

/// The orientations at a positive pixel that are as good a label as the one stored: the label
/// itself, every clear turn whose neighbours on both sides are clear too (one turn or more inside
/// a clear run, so a small error does not reach a blocked turn), and each of these turned 180 deg
/// about its approach, which for a parallel-jaw gripper is the same grasp. The label first; at
/// most 2 x turns, none twice.
std::vector<Eigen::Quaternionf> equally_good_orientations(const PositivePixel& p);

/// One image of a scene as stored.
struct ImageRecord {
  cv::Mat1f depth;   ///< m, NaN = no reading (millimetre resolution, as stored)
  cv::Mat1b label;   ///< PixelLabel values (image_labels.hpp): 0 unlabelled, 1 negative, 2 positive
  std::vector<PositivePixel> positives;
};

/// DIR/scenes/NNNNNN (six digits).
std::string scene_dir(const std::string& dir, int scene);
/// Path of image `image`'s file `what` ("depth.png", "labels.png", "positives.f32") in a scene folder.
std::string image_file(const std::string& scene_folder, int image, const std::string& what);

/// Writes an image's three files into `scene_folder` (which must exist).
tl::expected<void, std::string> write_image(const std::string& scene_folder, int image, const ImageRecord& record);
/// Reads them back; every file must be there and agree in size with the others.
tl::expected<ImageRecord, std::string> read_image(const std::string& scene_folder, int image);

/// scene.json of a finished scene, as written (atomic) and read.
tl::expected<void, std::string> write_scene_json(const std::string& scene_folder, const nlohmann::json& scene);
/// nullopt when the scene is not finished (no scene.json); an error when it is there but unreadable.
tl::expected<std::optional<nlohmann::json>, std::string> read_scene_json(const std::string& scene_folder);

/// A row-major 4x4 as JSON, and back (an error when it is not 16 numbers).
nlohmann::json pose_to_json(const Eigen::Isometry3d& T);
tl::expected<Eigen::Isometry3d, std::string> pose_from_json(const nlohmann::json& j);

}  // namespace graspd::datagen
