#pragma once
/// @file
/// Mesh and URDF files written by the sim tests into a scratch folder of their own.

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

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

/// A Wavefront OBJ written as published object sets write them: parts ("o name"), polygons with
/// per-corner normals ("f a//n b//n ..."), 1-based indices counting over the whole file. Within a
/// part, corners at the same position are one vertex; parts never share a vertex, even where
/// they touch.
class ObjWriter {
 public:
  /// Starts a new part.
  void object(const std::string& name) {
    text_ << "o " << name << '\n';
    index_.clear();
  }
  /// A face through these corners (counter-clockwise seen from outside), one normal for all.
  void face(const std::vector<Eigen::Vector3f>& corners) {
    const Eigen::Vector3f n =
        (corners[1] - corners[0]).cross(corners[2] - corners[0]).normalized();
    text_ << "vn " << n.x() << ' ' << n.y() << ' ' << n.z() << '\n';
    ++normals_;
    std::string f = "f";
    for (const auto& c : corners) f += " " + std::to_string(vertex(c)) + "//" + std::to_string(normals_);
    text_ << f << '\n';
  }
  std::string text() const { return text_.str(); }

 private:
  int vertex(const Eigen::Vector3f& v) {
    const std::array<float, 3> key{v.x(), v.y(), v.z()};
    const auto [it, added] = index_.try_emplace(key, vertices_ + 1);
    if (added) {
      ++vertices_;
      text_.precision(9);
      text_ << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    }
    return it->second;
  }
  std::ostringstream text_;
  std::map<std::array<float, 3>, int> index_;
  int vertices_ = 0, normals_ = 0;
};

/// How box_faces writes each face of a box.
enum class BoxFaces {
  quads,            ///< one quad per face
  collinear_quads,  ///< edge midpoints are corners; each face is three quads fanned from a corner,
                    ///< each with a corner on a straight edge (a 180-degree corner)
  octagons,         ///< edge midpoints are corners; each face one 8-gon
  grid,             ///< each face a grid of grid x grid quads
};

/// The six faces of the box [lo, hi] into `obj`'s current part, outward.
inline void box_faces(ObjWriter& obj, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, BoxFaces how,
                      int grid = 4) {
  for (int axis = 0; axis < 3; ++axis) {
    for (const int side : {0, 1}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // (u, v, axis) right-handed
      // Corner of the face at (a, b) in [0, 1]^2 along u and v.
      const auto at = [&](float a, float b) {
        Eigen::Vector3f p;
        p[axis] = side ? hi[axis] : lo[axis];
        p[u] = lo[u] + a * (hi[u] - lo[u]);
        p[v] = lo[v] + b * (hi[v] - lo[v]);
        return p;
      };
      // Counter-clockwise in (u, v) faces +axis; the low side is turned around.
      const auto emit = [&](std::vector<Eigen::Vector3f> corners) {
        if (!side) std::reverse(corners.begin(), corners.end());
        obj.face(corners);
      };
      if (how == BoxFaces::grid) {
        for (int i = 0; i < grid; ++i)
          for (int j = 0; j < grid; ++j) {
            const float a0 = static_cast<float>(i) / grid, a1 = static_cast<float>(i + 1) / grid;
            const float b0 = static_cast<float>(j) / grid, b1 = static_cast<float>(j + 1) / grid;
            emit({at(a0, b0), at(a1, b0), at(a1, b1), at(a0, b1)});
          }
        continue;
      }
      const std::vector<Eigen::Vector3f> ring = {at(0, 0),    at(0.5f, 0), at(1, 0),    at(1, 0.5f),
                                                 at(1, 1),    at(0.5f, 1), at(0, 1),    at(0, 0.5f)};
      switch (how) {
        case BoxFaces::quads: emit({ring[0], ring[2], ring[4], ring[6]}); break;
        case BoxFaces::octagons: emit(ring); break;
        default:
          emit({ring[0], ring[1], ring[2], ring[3]});
          emit({ring[0], ring[3], ring[4], ring[5]});
          emit({ring[0], ring[5], ring[6], ring[7]});
      }
    }
  }
}

}  // namespace graspd::sim::testing
