/// @file
/// The object catalog's mesh files (OBJ, STL, PLY through assimp): any file gives a mesh or a
/// std::runtime_error naming the problem. The first byte picks the file's extension (assimp
/// chooses its importer by it), the rest is the file.

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "harness.hpp"
#include "graspd/sim/mesh_io.hpp"
#include "scratch_file.hpp"

GRASPD_FUZZ_HARNESS(mesh) {
  static const graspd::fuzz::ScratchDir dir;
  if (size < 1) return 0;
  static const char* const kExtensions[] = {"obj", "stl", "ply"};
  const std::string name = std::string("mesh.") + kExtensions[data[0] % 3];
  try {
    (void)graspd::sim::load_mesh(dir.write(name, data + 1, size - 1));
    ++graspd::fuzz::accepted;
  } catch (const std::runtime_error&) {
  }
  return 0;
}
