// Mesh files through assimp: OBJ, STL and PLY written here and read back as closed, centred,
// outward meshes; bad files give errors that name them.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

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
  // A PLY header that never ends made assimp read forever (fuzzing found it); graspd reads PLY
  // itself now (the fuzzer found two more ways to hurt assimp's reader, below), also when a file
  // without a name assimp knows begins as PLY (assimp would take it for PLY by its first bytes).
  const std::string unended = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty \n0 0 0\n";
  write_text(dir / "unended.ply", unended);
  expect_error((dir / "unended.ply").string(), "'property' is not a header line");
  write_text(dir / "unended", unended);
  expect_error((dir / "unended").string(), "'property' is not a header line");
  write_text(dir / "short.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n");
  expect_error((dir / "short.ply").string(), "PLY header line 5: the file ends before the header's end_header line");
  // So did one whose end_header had other bytes after it on its line (fuzzing again:
  // fuzz/regressions/mesh/ply-end_header-not-a-line).
  write_text(dir / "glued.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\xff\xff\n0\n");
  expect_error((dir / "glued.ply").string(), "PLY header line 5: 'end_header\xff\xff' is not a header line");
  write_text(dir / "glued2.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nxend_header\n0\n");
  expect_error((dir / "glued2.ply").string(), "'xend_header' is not a header line");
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

/// The tetrahedron (0,0,0), (x0,0,0), (0,1,0), (0,0,1), faces outward, as a PLY file of this format
/// (ascii, binary_little_endian, binary_big_endian), with a uchar colour per vertex.
std::string tetra_ply(const std::string& format, float x0 = 1.0f) {
  std::string ply = "ply\nformat " + format +
                    " 1.0\ncomment a tetrahedron\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nproperty uchar red\nelement face 4\nproperty list uchar int vertex_indices\n"
                    "end_header\n";
  const float corners[4][3] = {{0, 0, 0}, {x0, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  if (format == "ascii") {
    std::ostringstream s;
    s.precision(9);
    for (const auto& c : corners) s << c[0] << ' ' << c[1] << ' ' << c[2] << " 200\n";
    for (const auto& f : faces) s << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
    return ply + s.str();
  }
  const bool swap = (format == "binary_big_endian") != (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__);
  const auto put = [&](const void* value, std::size_t size) {
    std::string bytes(static_cast<const char*>(value), size);
    if (swap) std::reverse(bytes.begin(), bytes.end());
    ply += bytes;
  };
  for (const auto& c : corners) {
    for (const float v : c) put(&v, sizeof v);
    ply += '\xc8';
  }
  for (const auto& f : faces) {
    ply += '\3';
    for (const int32_t i : f) put(&i, sizeof i);
  }
  return ply;
}

TEST(MeshIo, PlyIsReadAlikeInAsciiAndBothBinaryByteOrders) {
  MeshLoadOptions as_is;
  as_is.centre = false;
  for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    const TriangleMesh m = load_text("tetra-" + format + ".ply", tetra_ply(format), as_is);
    EXPECT_EQ(m.vertices.size(), 4u) << format;
    EXPECT_EQ(m.triangles.size(), 4u) << format;
    EXPECT_TRUE(m.is_closed()) << format;
    EXPECT_NEAR(m.volume(), 1.0 / 6.0, 1e-6) << format;
    EXPECT_TRUE(m.bounds().max().isApprox(Eigen::Vector3f(1, 1, 1))) << format;
  }
}

// assimp 5.2 misread a binary PLY whose data begins with a line feed or carriage return byte: it
// skipped it, and every value after it was shifted (x = 1.0000012 came back as 5.8e-39).
TEST(MeshIo, BinaryPlyWhoseDataBeginsWithALineEndByteIsReadAsWritten) {
  MeshLoadOptions as_is;
  as_is.centre = false;
  for (const std::uint32_t bits : {0x3f80000au, 0x3f80000du}) {  // little endian: 0a 00 80 3f, 0d 00 80 3f
    float x0 = 0;
    std::memcpy(&x0, &bits, sizeof x0);
    // The tetrahedron with the first vertex moved to (x0, 0, 0) and the second to the origin.
    std::string ply = tetra_ply("binary_little_endian", 0.0f);
    const std::size_t body = ply.find("end_header\n") + 11;
    ASSERT_EQ(ply.compare(body, 4, std::string(4, '\0')), 0);
    ply.replace(body, 4, std::string(reinterpret_cast<const char*>(&x0), 4));
    const TriangleMesh m = load_text("line-end-first.ply", ply, as_is);
    EXPECT_EQ(m.triangles.size(), 4u);
    EXPECT_FLOAT_EQ(m.bounds().max().x(), x0);
    EXPECT_FLOAT_EQ(m.bounds().min().x(), 0.0f);
  }
}

/// Writes the file, and expects load_mesh to refuse it for this reason.
void expect_refused(const std::string& name, const std::string& text, const std::string& reason) {
  const auto path = scratch_dir() / name;
  write_text(path, text);
  try {
    load_mesh(path.string());
    ADD_FAILURE() << name << " loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
  }
}

// The fuzzer found that assimp 5.2 allocates what a PLY file's counts say before it reads what
// follows: a face list of 4000000000 indices (32 GB; fuzz/regressions/mesh/ply-list-count-out-of-memory)
// or 400000000 vertices in a file of three lines. graspd's reader keeps only what the file holds.
TEST(MeshIo, PlyCountsBeyondWhatTheFileHoldsAreRefusedWithoutBeingAllocated) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uint int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  expect_refused("long-list.ply", header + "4000000000 0 1 2\n",
                 "the file ends inside face 0 of 1 (property 'vertex_indices')");
  std::string many_vertices = header;
  many_vertices.replace(many_vertices.find("vertex 3"), 8, "vertex 400000000");
  expect_refused("many-vertices.ply", many_vertices + "3 0 1 2\n",
                 "the file ends inside vertex 4 of 400000000 (property 'y')");
  // The same in a binary file: a uint list count of 4000000000.
  std::string binary = tetra_ply("binary_little_endian");
  binary.replace(binary.find("list uchar"), 10, "list uint");
  const std::uint32_t huge = 4000000000u;
  std::string counted = binary.substr(0, binary.size() - 13 * 4);
  counted += std::string(reinterpret_cast<const char*>(&huge), 4) + std::string(12, '\0');
  expect_refused("long-list-binary.ply", counted, "the file ends inside face 0 of 4");
  std::string no_properties = header;
  const std::string faces = "element face 1\nproperty list uint int vertex_indices\n";
  no_properties.replace(no_properties.find(faces), faces.size(), "element nothing 4000000000\n");
  expect_refused("nothing.ply", no_properties, "element 'nothing' has 4000000000 instances but no properties");
}

TEST(MeshIo, PlyValuesOfTheWrongKindAreRefusedWithTheirLine) {
  const std::string ply = tetra_ply("ascii");
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string s = ply;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  expect_refused("type.ply", with("property float z", "property uintt z"), "PLY header line 7: unknown type 'uintt'");
  expect_refused("format.ply", with("format ascii", "format text"), "unknown format 'text'");
  expect_refused("float-count.ply", with("list uchar", "list float"), "a list's count is of an integer type");
  expect_refused("nan.ply", with("0 1 0 200", "0 nan 0 200"),
                 "PLY line 14, vertex 2 of 4 (property 'y'): a coordinate");
  expect_refused("huge.ply", with("0 1 0 200", "0 1e300 0 200"), "(property 'y'): a coordinate that is not a finite");
  expect_refused("word.ply", with("0 1 0 200", "0 one 0 200"), "PLY line 14, vertex 2 of 4 (property 'y'): 'one'");
  expect_refused("colour.ply", with("0 1 0 200", "0 1 0 300"), "'300' is not a value of type uchar");
  expect_refused("index.ply", with("3 1 2 3", "3 1 2.5 3"), "PLY line 19, face 3 of 4 (property 'vertex_indices')");
  std::string negative = with("list uchar int", "list char int");
  negative.replace(negative.rfind("3 1 2 3"), 1, "-1");
  expect_refused("negative.ply", negative, "a list of -1 values");
  expect_refused("no-z.ply", with("property float z\n", ""), "element 'vertex' has no x, y and z properties");
  expect_refused("short.ply", ply.substr(0, ply.size() - 4), "the file ends inside face 3 of 4");
}

// A binary STL's 80-byte header is free text: one that begins with "ply" is still an STL, because
// assimp knows the format by the name. A file whose name assimp does not know is read as PLY
// when it begins as PLY.
TEST(MeshIo, AFileIsReadAsPlyByItsNameOrElseByItsFirstBytes) {
  std::string stl = "ply2stl output";
  stl.resize(80, ' ');
  const std::uint32_t count = 4;
  stl += std::string(reinterpret_cast<const char*>(&count), 4);
  const float corners[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& f : faces) {
    const float normal[3] = {0, 0, 0};
    stl += std::string(reinterpret_cast<const char*>(normal), sizeof normal);
    for (const int i : f) stl += std::string(reinterpret_cast<const char*>(corners[i]), sizeof corners[i]);
    stl += std::string(2, '\0');
  }
  EXPECT_EQ(load_text("ply-titled.stl", stl).triangles.size(), 4u);
  EXPECT_EQ(load_text("tetra-without-a-name", tetra_ply("binary_big_endian")).triangles.size(), 4u);
  EXPECT_EQ(load_text("tetra.PLY", tetra_ply("ascii")).triangles.size(), 4u);
}

}  // namespace
}  // namespace graspd::sim
