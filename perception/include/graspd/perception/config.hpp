#pragma once
/// @file
/// The perception worker's configuration: the `perception:` section of graspd's YAML.

#include <string>
#include <vector>

namespace graspd {

class ConfigSection;
class ConfigSummary;

struct PerceptionConfig {
  double min_depth = 0.2;             ///< m, readings nearer are dropped (thesis §4.2)
  double max_depth = 2.0;             ///< m, readings farther are dropped (GP-net+'s far model reads to 2 m)
  int average_frames = 1;             ///< nan-mean over the last N frames of a stream (10 on the real robot, §5.4)
  double average_max_age_s = 2.0;     ///< frames older than this are not averaged in
  /// m. The planner takes a voxel for solid up to its faces, and one within half its diagonal of
  /// the object (at least planner.object_tolerance) for the object: at 2 cm the table under a low
  /// object was the object, at 1 cm the fingertips of a grasp on a lying object met the table's top
  /// voxels a centimetre above the table (docs/benchmarks.md).
  double octomap_resolution = 0.005;
  int octomap_pixel_stride = 2;       ///< every n-th pixel in u and v goes into the map
  /// "frame": each frame is planned against a map of that frame alone (the thesis's protocols see
  /// one view); "kept": against the map of its stream kept over its frames (planner/scene_map.hpp;
  /// frames without a stream_id still get a map of their own).
  std::string map = "frame";
  /// px: where a pixel has no reading (a depth camera's holes at edges and dark spots), the
  /// frame's sight lines (planner.unseen_space) take the nearest reading within this many pixels
  /// as how far that line was seen; none there, nothing along it was (0: never).
  int sight_hole_fill_px = 8;
  /// A hole wider than that: "unseen", nothing along it was seen; "seen_through", the camera saw
  /// through to beyond its range (a camera whose only wide holes are where nothing is in range, as
  /// graspd-sim's, which renders no room around its furniture).
  std::string sight_wide_holes = "seen_through";
  int max_image_dimension = 8192;     ///< px, larger frames are rejected as absurd
  int min_image_dimension = 8;        ///< px

  /// Reads its section of the YAML over the defaults (load_config; unknown keys are errors).
  void read(ConfigSection& section);
  /// Its part of the start-up log line (Config::summary).
  void summarize(ConfigSummary& summary) const;
  std::vector<std::string> validate() const;
};

}  // namespace graspd
