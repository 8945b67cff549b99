/// @file
/// graspctl's camera JSON (--camera FILE): any text is read or refused with a message.

#include <cstddef>
#include <cstdint>

#include "harness.hpp"
#include <nlohmann/json.hpp>

#include "graspd/formats/files.hpp"
#include "scratch_file.hpp"

GRASPD_FUZZ_HARNESS(camera_json) {
  static const graspd::fuzz::ScratchDir dir;
  const auto camera = graspd::formats::read_camera_file(dir.write("camera.json", data, size));
  if (!camera) return 0;
  (void)graspd::formats::camera_to_json(*camera).dump();
  ++graspd::fuzz::accepted;
  return 0;
}
