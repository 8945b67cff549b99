#pragma once
/// @file
/// Mesh and URDF files written by the sim tests into a scratch folder of their own.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "graspd/sim/mesh.hpp"
#include "graspd/testing/scratch_dir.hpp"

namespace graspd::sim::testing {

using graspd::testing::scratch_dir;

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

/// A Wavefront OBJ of the mesh (1-based indices), moved by `offset`.
inline std::string obj_text(const TriangleMesh& m, const Eigen::Vector3f& offset = Eigen::Vector3f::Zero()) {
  std::ostringstream s;
  s.precision(9);  // float round trip
  for (const auto& v : m.vertices)
    s << "v " << v.x() + offset.x() << ' ' << v.y() + offset.y() << ' ' << v.z() + offset.z() << '\n';
  for (const auto& t : m.triangles) s << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  return s.str();
}

}  // namespace graspd::sim::testing
