#pragma once
/// @file
/// Object meshes from files (OBJ, STL, PLY, and whatever else assimp reads), for scenes built
/// from mesh data sets (YCB, BigBIRD, EGAD; thesis §5.2.1) instead of procedural shapes.

#include <cstddef>
#include <string>

#include "graspd/sim/mesh.hpp"

namespace graspd::sim {

/// How load_mesh reads a file.
struct MeshLoadOptions {
  /// Larger meshes are refused, not simplified: the elastic-foundation contact of the grasp trials
  /// costs per triangle, and vertex clustering would break the closed surface it needs.
  std::size_t max_triangles = 2000;
  float unit = 1.0f;  ///< metres per file unit (0.001 for millimetre files)
};

/// The triangles of every mesh in the file as one TriangleMesh: polygons triangulated, node
/// transforms applied, vertices at identical positions joined, degenerate triangles dropped,
/// a closed mesh turned outward if it was inside out, scaled by options.unit and centred on its
/// bounding box (the object frame). Throws std::runtime_error naming the path: unreadable file
/// (with assimp's message), no triangles, or more than options.max_triangles.
TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options = {});

}  // namespace graspd::sim
