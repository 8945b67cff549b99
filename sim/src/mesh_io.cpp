#include "graspd/sim/mesh_io.hpp"

#include <array>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

namespace graspd::sim {
namespace {

std::runtime_error load_error(const std::string& path, const std::string& what) {
  return std::runtime_error("load_mesh: " + path + ": " + what);
}

/// The mesh without the vertices no triangle uses (they would widen the bounds).
TriangleMesh without_unused_vertices(const TriangleMesh& m) {
  std::vector<int> index(m.vertices.size(), -1);
  TriangleMesh out;
  for (const auto& t : m.triangles) {
    Eigen::Vector3i u;
    for (int k = 0; k < 3; ++k) {
      if (index[t[k]] < 0) {
        index[t[k]] = static_cast<int>(out.vertices.size());
        out.vertices.push_back(m.vertices[t[k]]);
      }
      u[k] = index[t[k]];
    }
    out.triangles.push_back(u);
  }
  return out;
}

}  // namespace

TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options) {
  Assimp::Importer importer;
  // Only positions matter; without normals and texture coordinates, JoinIdenticalVertices joins
  // the corners that faces share. Points, lines and zero-area triangles are dropped.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                          aiComponent_COLORS | aiComponent_TEXCOORDS);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyBool(AI_CONFIG_PP_FD_REMOVE, true);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_RemoveComponent | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_FindDegenerates | aiProcess_SortByPType | aiProcess_PreTransformVertices);
  if (scene == nullptr) throw load_error(path, importer.GetErrorString());
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) throw load_error(path, "assimp read an incomplete scene");

  // One mesh for all of the file's meshes; corners that meet across meshes are joined as well.
  TriangleMesh m;
  std::map<std::array<float, 3>, int> index_of;
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh& part = *scene->mMeshes[k];
    std::vector<int> index(part.mNumVertices);
    for (unsigned i = 0; i < part.mNumVertices; ++i) {
      const aiVector3D& v = part.mVertices[i];
      const auto [it, added] = index_of.try_emplace({v.x, v.y, v.z}, static_cast<int>(m.vertices.size()));
      if (added) m.vertices.emplace_back(options.unit * v.x, options.unit * v.y, options.unit * v.z);
      index[i] = it->second;
    }
    for (unsigned f = 0; f < part.mNumFaces; ++f) {
      const aiFace& face = part.mFaces[f];
      if (face.mNumIndices != 3) continue;
      const Eigen::Vector3i t(index[face.mIndices[0]], index[face.mIndices[1]], index[face.mIndices[2]]);
      if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
      if ((m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).squaredNorm() == 0) continue;
      m.triangles.push_back(t);
    }
  }
  if (m.triangles.empty()) throw load_error(path, "no triangles in the file");
  if (m.triangles.size() > options.max_triangles) {
    throw load_error(path, std::to_string(m.triangles.size()) + " triangles, more than the limit of " +
                               std::to_string(options.max_triangles) +
                               " (grasp trials cost per triangle): decimate the mesh first (e.g. quadric edge "
                               "collapse in MeshLab or Blender) or raise max_triangles");
  }
  if (m.is_closed() && m.volume() < 0) {
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  }
  return without_unused_vertices(m).centred();
}

}  // namespace graspd::sim
