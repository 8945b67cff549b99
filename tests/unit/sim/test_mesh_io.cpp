// Mesh files through assimp: OBJ, STL and PLY written here and read back as closed, centred,
// outward meshes; bad files give errors that name them.
#include <gtest/gtest.h>

#include "graspd/sim/mesh_io.hpp"
#include "mesh_files.hpp"

namespace graspd::sim {
namespace {

using testing::BoxFaces;
using testing::ObjWriter;
using testing::box_faces;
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

/// The file's mesh, read back.
TriangleMesh load_text(const std::string& name, const std::string& text, const MeshLoadOptions& options = {}) {
  const auto path = scratch_dir() / name;
  write_text(path, text);
  return load_mesh(path.string(), options);
}

void expect_closed_parts(const TriangleMesh& m, std::size_t parts, double volume) {
  ASSERT_EQ(m.part_count(), parts);
  for (std::size_t k = 0; k < parts; ++k) {
    EXPECT_TRUE(m.part(k).is_closed()) << "part " << k << ": " << m.part(k).open_edge_count() << " open edges";
    EXPECT_GT(m.part(k).volume(), 0) << "part " << k;
  }
  EXPECT_TRUE(m.is_closed());
  EXPECT_NEAR(m.volume(), volume, 1e-4 * volume);
}

// assimp's Triangulate fans a quad from its first corner: where that corner's neighbours lie on a
// straight edge, the first triangle has zero area, is dropped, and the closed box opens.
TEST(MeshIo, QuadsWithACornerOnAStraightEdgeStayClosed) {
  ObjWriter obj;
  obj.object("box");
  box_faces(obj, {0, 0, 0}, {0.04f, 0.04f, 0.04f}, BoxFaces::collinear_quads);
  const TriangleMesh m = load_text("collinear_quads.obj", obj.text());
  expect_closed_parts(m, 1, 0.04 * 0.04 * 0.04);
  EXPECT_EQ(m.triangles.size(), 36u);  // 18 quads, two triangles each
  for (const auto& t : m.triangles) {
    EXPECT_GT((m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm(), 0);
  }
}

// assimp's FindDegenerates drops every triangle under 1e-6 file units^2 unless told not to: in a
// file in metres, every face under 1 mm^2 (a convex decomposition's small parts, fine quads).
TEST(MeshIo, SmallTrianglesOfAMetreFileAreKept) {
  ObjWriter obj;
  obj.object("fine");
  box_faces(obj, {0, 0, 0}, {0.01f, 0.01f, 0.01f}, BoxFaces::grid, 8);  // 1.25 mm quads
  const TriangleMesh m = load_text("fine_box.obj", obj.text());
  EXPECT_EQ(m.triangles.size(), 6u * 8 * 8 * 2);
  expect_closed_parts(m, 1, 1e-6);
}

TEST(MeshIo, NgonsWithPerCornerNormalsAreTriangulatedBetweenTheirCorners) {
  ObjWriter obj;
  obj.object("octagons");
  box_faces(obj, {0, 0, 0}, {0.04f, 0.02f, 0.03f}, BoxFaces::octagons);
  // A concave n-gon: an L-shaped prism, its caps one hexagon each, its sides quads.
  obj.object("l_prism");
  const std::vector<Eigen::Vector2f> l = {{0, 0}, {0.03f, 0}, {0.03f, 0.01f}, {0.01f, 0.01f}, {0.01f, 0.03f}, {0, 0.03f}};
  std::vector<Eigen::Vector3f> top, bottom;
  for (const auto& p : l) top.emplace_back(p.x() + 0.1f, p.y(), 0.01f);
  for (auto it = l.rbegin(); it != l.rend(); ++it) bottom.emplace_back(it->x() + 0.1f, it->y(), 0.0f);
  obj.face(top);
  obj.face(bottom);
  for (std::size_t i = 0; i < l.size(); ++i) {
    const auto& a = l[i];
    const auto& b = l[(i + 1) % l.size()];
    obj.face({{a.x() + 0.1f, a.y(), 0}, {b.x() + 0.1f, b.y(), 0}, {b.x() + 0.1f, b.y(), 0.01f}, {a.x() + 0.1f, a.y(), 0.01f}});
  }
  const TriangleMesh m = load_text("ngons.obj", obj.text());
  expect_closed_parts(m, 2, 0.04 * 0.02 * 0.03 + 0.01 * (0.03 * 0.03 - 0.02 * 0.02));
  EXPECT_EQ(m.part(0).triangles.size(), 6u * 6);  // an octagon is six triangles
  EXPECT_EQ(m.part(1).triangles.size(), 2u * 4 + 6u * 2);
}

// The parts of a convex decomposition touch: joined across parts, the shared face's edges would be
// in four triangles and neither part closed.
TEST(MeshIo, PartsThatTouchStayApartAndClosedEach) {
  ObjWriter obj;
  obj.object("lower");
  box_faces(obj, {0, 0, 0}, {0.04f, 0.04f, 0.02f}, BoxFaces::collinear_quads);
  obj.object("upper");
  box_faces(obj, {0, 0, 0.02f}, {0.04f, 0.04f, 0.05f}, BoxFaces::collinear_quads);
  obj.object("handle");  // small: its faces are under 1 mm^2
  box_faces(obj, {0.04f, 0.015f, 0.02f}, {0.0408f, 0.0158f, 0.0208f}, BoxFaces::quads);
  const TriangleMesh m = load_text("vhacd.obj", obj.text());
  expect_closed_parts(m, 3, 0.04 * 0.04 * 0.05 + 0.0008 * 0.0008 * 0.0008);
  EXPECT_TRUE(m.bounds().max().isApprox(Eigen::Vector3f(0.0204f, 0.02f, 0.025f), 1e-4f));
}

TEST(MeshIo, TriangulatedPolygonsHaveNoZeroAreaTriangles) {
  // A triangle with a corner at the middle of each edge, and a square with three corners on one side.
  for (const std::vector<Eigen::Vector3f>& polygon :
       {std::vector<Eigen::Vector3f>{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1.5f, 1, 0}, {1, 2, 0}, {0.5f, 1, 0}},
        std::vector<Eigen::Vector3f>{{0, 0, 0}, {0.25f, 0, 0}, {0.5f, 0, 0}, {0.75f, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}}) {
    const auto triangles = triangulate_polygon(polygon);
    ASSERT_EQ(triangles.size(), polygon.size() - 2);
    double area = 0;
    for (const auto& t : triangles) {
      const Eigen::Vector3f n = (polygon[t[1]] - polygon[t[0]]).cross(polygon[t[2]] - polygon[t[0]]);
      EXPECT_GT(n.z(), 1e-6f) << "a zero-area or flipped triangle";
      area += 0.5 * n.z();
    }
    EXPECT_NEAR(area, polygon.size() == 6 ? 2.0 : 1.0, 1e-6);
  }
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
  // A PLY header that never ends made assimp read forever (fuzzing found it): refused before assimp,
  // whatever the file is called.
  const std::string unended = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty \n0 0 0\n";
  write_text(dir / "unended.ply", unended);
  expect_error((dir / "unended.ply").string(), "no end_header line");
  write_text(dir / "unended.obj", unended);
  expect_error((dir / "unended.obj").string(), "no end_header line");
  // So did one whose end_header had other bytes after it on its line (fuzzing again:
  // fuzz/regressions/mesh/ply-end_header-not-a-line).
  write_text(dir / "glued.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\xff\xff\n0\n");
  expect_error((dir / "glued.ply").string(), "no end_header line");
  write_text(dir / "glued2.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nxend_header\n0\n");
  expect_error((dir / "glued2.ply").string(), "no end_header line");
  // A face naming a vertex the mesh does not have was read past the vertices (fuzzing:
  // fuzz/regressions/mesh/ply-face-index-past-the-vertices).
  write_text(dir / "far.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 8\n");
  expect_error((dir / "far.ply").string(), "face 0 refers to vertex 8 of a mesh with 3 vertices");
  write_text(dir / "box.obj", box_obj());
  MeshLoadOptions small;
  small.max_triangles = 10;
  expect_error((dir / "box.obj").string(), "12 triangles, more than the limit of 10", small);
}

}  // namespace
}  // namespace graspd::sim
