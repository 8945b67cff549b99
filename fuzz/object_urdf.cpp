/// @file
/// An object of the catalog given as pybullet and YCB publish them: a folder holding a URDF that
/// names its meshes. Input: the URDF, then (after a NUL byte) the OBJ file it may name as
/// "mesh.obj", which is left out where nothing follows. Any
/// pair is either an object the scenes can draw or an entry the catalog leaves out with its
/// reason (ConfigError when it was the only entry).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>

#include "harness.hpp"
#include "graspd/common/config.hpp"
#include "graspd/sim/objects.hpp"
#include "scratch_file.hpp"

GRASPD_FUZZ_HARNESS(object_urdf) {
  static const graspd::fuzz::ScratchDir dir;
  const auto* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
  const size_t urdf_size = nul ? static_cast<size_t>(nul - data) : size;
  const size_t mesh_offset = nul ? urdf_size + 1 : size;
  std::filesystem::remove_all(dir.path() / "objects");  // nothing of the last input stays
  dir.write("objects/thing/thing.urdf", data, urdf_size);
  if (mesh_offset < size) dir.write("objects/thing/mesh.obj", data + mesh_offset, size - mesh_offset);
  try {
    const auto catalog = graspd::sim::ObjectCatalog::from_directory((dir.path() / "objects").string());
    std::mt19937_64 rng(1);
    (void)catalog.draw(rng);
    ++graspd::fuzz::accepted;
  } catch (const graspd::ConfigError&) {
  }
  return 0;
}
