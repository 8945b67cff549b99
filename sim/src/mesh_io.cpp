#include "graspd/sim/mesh_io.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "internal/ply_reader.hpp"

namespace graspd::sim {
namespace {

std::runtime_error load_error(const std::string& path, const std::string& what) {
  return std::runtime_error("load_mesh: " + path + ": " + what);
}

/// All parts joined at identical positions into one part.
TriangleMesh welded(const TriangleMesh& m) {
  TriangleMesh out;
  std::map<std::array<float, 3>, int> index_of;
  std::vector<int> index(m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const auto& v = m.vertices[i];
    const auto [it, added] = index_of.try_emplace({v.x(), v.y(), v.z()}, static_cast<int>(out.vertices.size()));
    if (added) out.vertices.push_back(v);
    index[i] = it->second;
  }
  for (const auto& t : m.triangles) out.triangles.emplace_back(index[t[0]], index[t[1]], index[t[2]]);
  return out;
}

/// One part of the file: the faces of one node's meshes, corners joined at identical positions
/// (assimp gives every corner of an OBJ face with per-corner normals a vertex of its own).
class PartBuilder {
 public:
  void add_face(const std::vector<aiVector3D>& corners) {
    std::vector<int> ids;
    for (const auto& c : corners) {
      const auto [it, added] = index_of_.try_emplace({c.x, c.y, c.z}, static_cast<int>(mesh_.vertices.size()));
      if (added) mesh_.vertices.emplace_back(c.x, c.y, c.z);
      if (ids.empty() || ids.back() != it->second) ids.push_back(it->second);
    }
    while (ids.size() > 1 && ids.front() == ids.back()) ids.pop_back();
    if (ids.size() < 3) return;  // a point or a line
    std::vector<Eigen::Vector3f> positions;
    for (const int id : ids) positions.push_back(mesh_.vertices[static_cast<std::size_t>(id)]);
    for (const auto& t : triangulate_polygon(positions)) {
      const Eigen::Vector3i tri(ids[static_cast<std::size_t>(t[0])], ids[static_cast<std::size_t>(t[1])],
                                ids[static_cast<std::size_t>(t[2])]);
      const auto& v = mesh_.vertices;
      if ((v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]).squaredNorm() == 0) continue;
      mesh_.triangles.push_back(tri);
    }
  }
  TriangleMesh& mesh() { return mesh_; }

 private:
  TriangleMesh mesh_;
  std::map<std::array<float, 3>, int> index_of_;
};

/// The meshes of `node` and its children, in the file's frame. assimp passes on what a file says
/// (we run none of its validating steps): a face that names a vertex the mesh does not have (the
/// fuzzer found a PLY face "3 8 2 1" of four vertices, read past the vertices) or a node that
/// names a mesh the scene does not have is refused with a std::runtime_error.
void collect_parts(const aiScene& scene, const aiNode& node, const aiMatrix4x4& T_parent,
                   std::vector<TriangleMesh>& parts) {
  const aiMatrix4x4 T = T_parent * node.mTransformation;
  if (node.mNumMeshes > 0) {
    PartBuilder part;
    std::vector<aiVector3D> corners;
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      if (node.mMeshes[k] >= scene.mNumMeshes || scene.mMeshes[node.mMeshes[k]] == nullptr) {
        throw std::runtime_error("a node refers to mesh " + std::to_string(node.mMeshes[k]) + " of " +
                                 std::to_string(scene.mNumMeshes));
      }
      const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
      for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        corners.clear();
        for (unsigned i = 0; i < face.mNumIndices; ++i) {
          if (face.mIndices[i] >= mesh.mNumVertices || mesh.mVertices == nullptr) {
            throw std::runtime_error("face " + std::to_string(f) + " refers to vertex " +
                                     std::to_string(face.mIndices[i]) + " of a mesh with " +
                                     std::to_string(mesh.mNumVertices) + " vertices");
          }
          corners.push_back(T * mesh.mVertices[face.mIndices[i]]);
        }
        part.add_face(corners);
      }
    }
    if (!part.mesh().triangles.empty()) parts.push_back(std::move(part.mesh()));
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect_parts(scene, *node.mChildren[c], T, parts);
}

/// Twice the signed area of the 2-D triangle (a, b, c): positive counter-clockwise.
double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, v = c - a;
  return u.x() * v.y() - u.y() * v.x();
}

/// The smallest angle of the triangle, as its sine (for comparing ears).
double smallest_angle_sine(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const double area2 = std::abs(cross2(a, b, c));
  const double ab = (b - a).norm(), bc = (c - b).norm(), ca = (a - c).norm();
  // sin(angle at a) = area2 / (ab ca), and so on; the smallest is opposite the shortest edge.
  const double longest_pair = std::max({ab * ca, ab * bc, bc * ca});
  return longest_pair > 0 ? area2 / longest_pair : 0;
}

}  // namespace

std::vector<Eigen::Vector3i> triangulate_polygon(const std::vector<Eigen::Vector3f>& corners) {
  const int n = static_cast<int>(corners.size());
  std::vector<Eigen::Vector3i> out;
  if (n < 3) return out;
  if (n == 3) return {{0, 1, 2}};
  // The polygon's plane: Newell's normal, and two axes in it.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d a = corners[static_cast<std::size_t>(i)].cast<double>();
    const Eigen::Vector3d b = corners[static_cast<std::size_t>((i + 1) % n)].cast<double>();
    normal += Eigen::Vector3d((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                              (a.x() - b.x()) * (a.y() + b.y()));
  }
  std::vector<int> left(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) left[static_cast<std::size_t>(i)] = i;
  const auto fan = [&]() {
    for (std::size_t k = 1; k + 1 < left.size(); ++k) out.emplace_back(left[0], left[k], left[k + 1]);
    return out;
  };
  if (!(normal.norm() > 0)) return fan();
  normal.normalize();
  const Eigen::Vector3d x_axis = normal.unitOrthogonal(), y_axis = normal.cross(x_axis);
  std::vector<Eigen::Vector2d> q;
  for (const auto& c : corners) q.emplace_back(c.cast<double>().dot(x_axis), c.cast<double>().dot(y_axis));

  while (left.size() > 3) {
    const std::size_t m = left.size();
    std::size_t best = m;
    double best_quality = -1, best_turn = 0;
    std::size_t most_convex = m;
    for (std::size_t k = 0; k < m; ++k) {
      const int a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
      const double turn = cross2(q[a], q[b], q[c]);
      if (!(turn > 0)) continue;  // reflex, or a corner on a straight edge: no ear
      if (most_convex == m || turn > best_turn) {
        most_convex = k;
        best_turn = turn;
      }
      bool empty = true;  // no other corner inside the ear or on its boundary
      for (std::size_t j = 0; j < m && empty; ++j) {
        const int d = left[j];
        if (d == a || d == b || d == c || q[d] == q[a] || q[d] == q[b] || q[d] == q[c]) continue;
        empty = !(cross2(q[a], q[b], q[d]) >= 0 && cross2(q[b], q[c], q[d]) >= 0 && cross2(q[c], q[a], q[d]) >= 0);
      }
      if (!empty) continue;
      const double quality = smallest_angle_sine(q[a], q[b], q[c]);
      if (quality > best_quality) {
        best = k;
        best_quality = quality;
      }
    }
    if (best == m) best = most_convex;  // not a simple polygon: the sharpest convex corner
    if (best == m) return fan();        // no convex corner at all
    out.emplace_back(left[(best + m - 1) % m], left[best], left[(best + 1) % m]);
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(best));
  }
  out.emplace_back(left[0], left[1], left[2]);
  return out;
}

namespace {

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw load_error(path, "Unable to open file");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

/// Whether graspd reads the file as PLY itself (internal/ply_reader.hpp says why not assimp):
/// when it is called .ply, or when it begins as PLY and assimp knows no other format by its
/// name (assimp would then take it for PLY by its first bytes).
bool is_ply(const std::string& path, const Assimp::Importer& importer) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".ply") return true;
  if (!ext.empty() && importer.IsExtensionSupported(ext)) return false;
  std::ifstream in(path, std::ios::binary);
  std::string head(3, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return internal::begins_as_ply(head);
}

/// The PLY file's polygons as one part.
std::vector<TriangleMesh> ply_parts(const std::string& path) {
  internal::PlyMesh ply;
  try {
    ply = internal::read_ply(file_bytes(path));
  } catch (const std::runtime_error& e) {
    throw load_error(path, e.what());
  }
  PartBuilder part;
  std::vector<aiVector3D> corners;
  std::size_t begin = 0;
  for (std::size_t f = 0; f < ply.face_ends.size(); ++f) {
    corners.clear();
    for (std::size_t i = begin; i < ply.face_ends[f]; ++i) {
      const std::int64_t v = ply.face_indices[i];
      if (v < 0 || static_cast<std::uint64_t>(v) >= ply.vertices.size()) {
        throw load_error(path, "face " + std::to_string(ply.face_numbers[f]) + " refers to vertex " +
                                   std::to_string(v) + " of a mesh with " + std::to_string(ply.vertices.size()) +
                                   " vertices");
      }
      const Eigen::Vector3f& p = ply.vertices[static_cast<std::size_t>(v)];
      corners.emplace_back(p.x(), p.y(), p.z());
    }
    begin = ply.face_ends[f];
    part.add_face(corners);
  }
  if (part.mesh().triangles.empty()) return {};
  return {std::move(part.mesh())};
}

/// The parts of a file assimp reads (OBJ, STL, and whatever else it knows but PLY).
std::vector<TriangleMesh> assimp_parts(Assimp::Importer& importer, const std::string& path) {
  // Polygons as the file has them: assimp's Triangulate fans a quad from its first corner, which
  // gives a zero-area triangle where that corner's neighbours lie on a straight edge, and its
  // FindDegenerates drops every triangle under 1e-6 file units^2 (1 mm^2 of a metre file: the
  // small faces of convex decompositions). Either opens a closed mesh; we triangulate ourselves.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                          aiComponent_COLORS | aiComponent_TEXCOORDS);
  const aiScene* scene = importer.ReadFile(path, aiProcess_RemoveComponent);
  if (scene == nullptr) throw load_error(path, importer.GetErrorString());
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mRootNode == nullptr) {
    throw load_error(path, "assimp read an incomplete scene");
  }
  std::vector<TriangleMesh> parts;
  try {
    collect_parts(*scene, *scene->mRootNode, aiMatrix4x4(), parts);
  } catch (const std::runtime_error& e) {
    throw load_error(path, e.what());
  }
  return parts;
}

}  // namespace

TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options) {
  Assimp::Importer importer;
  const std::vector<TriangleMesh> parts = is_ply(path, importer) ? ply_parts(path) : assimp_parts(importer, path);
  TriangleMesh m;
  for (const auto& part : parts) m.append_parts(part);
  if (m.triangles.empty()) throw load_error(path, "no triangles in the file");
  if (m.triangles.size() > options.max_triangles) {
    throw load_error(path, std::to_string(m.triangles.size()) + " triangles, more than the limit of " +
                               std::to_string(options.max_triangles) +
                               " (grasp trials cost per triangle): decimate the mesh first (e.g. quadric edge "
                               "collapse in MeshLab or Blender) or raise max_triangles");
  }
  // Groups that only together close a surface are one part.
  const bool every_part_closed =
      std::all_of(parts.begin(), parts.end(), [](const TriangleMesh& p) { return p.is_closed(); });
  if (!every_part_closed && parts.size() > 1) {
    if (TriangleMesh whole = welded(m); whole.is_closed()) m = std::move(whole);
  }
  TriangleMesh out;
  for (TriangleMesh part : m.parts()) {
    if (part.is_closed() && part.volume() < 0) {
      for (auto& t : part.triangles) std::swap(t[1], t[2]);
    }
    out.append_parts(part);
  }
  for (auto& v : out.vertices) v *= options.unit;
  return options.centre ? out.centred() : out;
}

}  // namespace graspd::sim
