/// @file
/// The object catalog's PLY files, which graspd reads itself (sim/src/internal/ply_reader.hpp):
/// any file gives a mesh or a std::runtime_error naming the problem. The mesh harness reaches the
/// same reader through one input in three; this one spends every input on it, at the rate of
/// graspd's own instrumented code rather than that of assimp's OBJ reader (a 16 MB buffer per
/// file).

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "graspd/sim/mesh_io.hpp"
#include "harness.hpp"
#include "scratch_file.hpp"

GRASPD_FUZZ_HARNESS(ply) {
  static const graspd::fuzz::ScratchDir dir;
  try {
    (void)graspd::sim::load_mesh(dir.write("mesh.ply", data, size));
    ++graspd::fuzz::accepted;
  } catch (const std::runtime_error&) {
  }
  return 0;
}
