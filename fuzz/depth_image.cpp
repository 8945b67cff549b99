/// @file
/// graspctl's depth images (--depth FILE: a 16-bit PNG in millimetres or a float TIFF in metres):
/// any file is read and converted to metres, or refused with a message. OpenCV picks the decoder
/// from the file's first bytes, so one harness covers both formats (and any other OpenCV reads).

#include <cstddef>
#include <cstdint>

#include "harness.hpp"
#include "graspd/formats/files.hpp"
#include "scratch_file.hpp"

GRASPD_FUZZ_HARNESS(depth_image) {
  static const graspd::fuzz::ScratchDir dir;
  const auto image = graspd::formats::read_depth_image(dir.write("depth", data, size));
  if (!image || image->total() > 4096 * 4096) return 0;
  (void)graspd::formats::depth_in_metres(*image, 0.001);
  ++graspd::fuzz::accepted;
  return 0;
}
