// Mesh files through assimp: OBJ, STL and PLY written here and read back as closed, centred,
// outward meshes; bad files give errors that name them.
#include <gtest/gtest.h>

#include "graspd/sim/mesh_io.hpp"
#include "mesh_files.hpp"

namespace graspd::sim {
namespace {

using testing::scratch_dir;
using testing::write_text;

/// A 2 x 3 x 4 box (file units) with its corner at `origin`: the corners and the faces as quads
/// (counter-clockwise seen from outside, 1-based).
constexpr const char* kBoxCorners = "0 0 0\n2 0 0\n0 3 0\n2 3 0\n0 0 4\n2 0 4\n0 3 4\n2 3 4\n";
constexpr int kBoxQuads[6][4] = {{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 2, 6, 5}, {3, 7, 8, 4}, {1, 5, 7, 3}, {2, 4, 8, 6}};

std::string box_obj() {
  std::string s = "# box in two groups\n";
  std::istringstream corners(kBoxCorners);
  for (std::string line; std::getline(corners, line);) s += "v " + line + "\n";
  for (int f = 0; f < 6; ++f) {
    if (f == 0 || f == 3) s += f == 0 ? "g lower\n" : "g upper\n";
    s += "f";
    for (int k : kBoxQuads[f]) s += " " + std::to_string(k);
    s += "\n";
  }
  return s;
}

void expect_box(const TriangleMesh& m, float scale) {
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_TRUE(m.is_closed());
  EXPECT_NEAR(m.volume(), 24.0 * scale * scale * scale, 1e-6 * 24 * scale * scale * scale);
  EXPECT_TRUE(m.bounds().min().isApprox(-0.5f * scale * Eigen::Vector3f(2, 3, 4), 1e-6f));
  EXPECT_TRUE(m.bounds().max().isApprox(0.5f * scale * Eigen::Vector3f(2, 3, 4), 1e-6f));
}

TEST(MeshIo, ObjQuadsInGroupsBecomeOneCentredClosedMesh) {
  const auto path = scratch_dir() / "box.obj";
  write_text(path, box_obj());
  expect_box(load_mesh(path.string()), 1.0f);
  MeshLoadOptions millimetres;
  millimetres.unit = 0.001f;
  expect_box(load_mesh(path.string(), millimetres), 0.001f);
}

TEST(MeshIo, StlCornersAreJoinedAcrossFacets) {
  // ASCII STL repeats every corner per facet; a closed tetrahedron comes back with 4 vertices.
  const char* tetra =
      "solid tetra\n"
      " facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n   vertex 1 0 0\n  endloop\n endfacet\n"
      " facet normal 0 -1 0\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 0 1\n  endloop\n endfacet\n"
      " facet normal -1 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 0 0 1\n   vertex 0 1 0\n  endloop\n endfacet\n"
      " facet normal 1 1 1\n  outer loop\n   vertex 1 0 0\n   vertex 0 1 0\n   vertex 0 0 1\n  endloop\n endfacet\n"
      "endsolid tetra\n";
  const auto path = scratch_dir() / "tetra.stl";
  write_text(path, tetra);
  const TriangleMesh m = load_mesh(path.string());
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_TRUE(m.is_closed());
  EXPECT_NEAR(m.volume(), 1.0 / 6.0, 1e-6);
  EXPECT_LT(m.bounds().center().norm(), 1e-6f);
}

TEST(MeshIo, PlyInsideOutIsTurnedOutwardAndDegenerateFacesDropped) {
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 7\nproperty list uchar int vertex_indices\nend_header\n";
  ply += kBoxCorners;
  for (const auto& q : kBoxQuads) {  // reversed winding, quads as they are
    ply += "4 " + std::to_string(q[3] - 1) + " " + std::to_string(q[2] - 1) + " " + std::to_string(q[1] - 1) + " " +
           std::to_string(q[0] - 1) + "\n";
  }
  ply += "3 0 0 1\n";  // degenerate: a repeated corner
  const auto path = scratch_dir() / "box.ply";
  write_text(path, ply);
  expect_box(load_mesh(path.string()), 1.0f);
}

TEST(MeshIo, BadFilesNameThemselvesAndAssimpsReason) {
  const auto dir = scratch_dir();
  const auto expect_error = [](const std::string& path, const std::string& reason, const MeshLoadOptions& o = {}) {
    try {
      load_mesh(path, o);
      ADD_FAILURE() << path << " loaded";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
  };
  expect_error((dir / "missing.obj").string(), "nable to open");
  write_text(dir / "broken.ply", "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nend_header\n1 2\n");
  expect_error((dir / "broken.ply").string(), "");
  write_text(dir / "broken.stl", "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0\n");
  expect_error((dir / "broken.stl").string(), "");
  write_text(dir / "box.obj", box_obj());
  MeshLoadOptions small;
  small.max_triangles = 10;
  expect_error((dir / "box.obj").string(), "12 triangles, more than the limit of 10", small);
}

}  // namespace
}  // namespace graspd::sim
