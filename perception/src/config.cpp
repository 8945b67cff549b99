#include "graspd/perception/config.hpp"


#include "graspd/common/config_section.hpp"

namespace graspd {

void PerceptionConfig::read(ConfigSection& r) {
  r.get("min_depth", min_depth).get("max_depth", max_depth)
      .get("average_frames", average_frames).get("average_max_age_s", average_max_age_s)
      .get("octomap_resolution", octomap_resolution)
      .get("octomap_pixel_stride", octomap_pixel_stride).get("map", map)
      .get("sight_hole_fill_px", sight_hole_fill_px).get("sight_wide_holes", sight_wide_holes)
      .get("max_image_dimension", max_image_dimension)
      .get("min_image_dimension", min_image_dimension);
}

std::vector<std::string> PerceptionConfig::validate() const {
  std::vector<std::string> e;
  require(e, min_depth > 0 && max_depth > min_depth, "perception: need 0 < min_depth < max_depth");
  require(e, average_frames >= 1 && average_frames <= 100, "perception.average_frames must be in [1, 100]");
  require(e, average_max_age_s > 0, "perception.average_max_age_s must be > 0");
  require(e, octomap_resolution >= 0.002 && octomap_resolution <= 0.5,
          "perception.octomap_resolution must be in [0.002, 0.5] m");
  require(e, octomap_pixel_stride >= 1 && octomap_pixel_stride <= 32,
          "perception.octomap_pixel_stride must be in [1, 32]");
  require(e, min_image_dimension >= 1 && max_image_dimension >= min_image_dimension,
          "perception: need 1 <= min_image_dimension <= max_image_dimension");
  require(e, sight_hole_fill_px >= 0 && sight_hole_fill_px <= 64, "perception.sight_hole_fill_px must be in [0, 64]");
  require(e, sight_wide_holes == "unseen" || sight_wide_holes == "seen_through",
          "perception.sight_wide_holes must be 'unseen' or 'seen_through' (got '" + sight_wide_holes + "')");
  require(e, map == "frame" || map == "kept", "perception.map must be 'frame' or 'kept' (got '" + map + "')");
  return e;
}

void PerceptionConfig::summarize(ConfigSummary& s) const {
  s.emit("depth_range", "[" + std::to_string(min_depth) + ", " + std::to_string(max_depth) + "]");
  s.emit("average_frames", average_frames);
  s.emit("octomap_resolution", octomap_resolution);
  s.emit("map", map);
}

}  // namespace graspd
