#pragma once
/// @file
/// Object meshes from files (OBJ, STL, PLY, and whatever else assimp reads), for scenes built
/// from mesh data sets (YCB, BigBIRD, EGAD, pybullet's objects; thesis §5.2.1) instead of
/// procedural shapes.

#include <cstddef>
#include <string>
#include <vector>

#include "graspd/sim/mesh.hpp"

namespace graspd::sim {

/// How load_mesh reads a file.
struct MeshLoadOptions {
  /// Larger meshes are refused, not simplified: the elastic-foundation contact of the grasp trials
  /// costs per triangle, and vertex clustering would break the closed surface it needs.
  std::size_t max_triangles = 2000;
  float unit = 1.0f;  ///< metres per file unit (0.001 for millimetre files)
  /// Centre the mesh on its bounding box (the object frame); false keeps the file's frame (a
  /// URDF's collision and visual meshes share the link frame).
  bool centre = true;
};

/// The triangles of the file as a TriangleMesh whose parts are the file's objects and groups
/// (OBJ `o`/`g`, assimp's nodes; the parts of a convex decomposition), node transforms applied.
/// Vertices at identical positions are joined within a part, never across parts, so parts that
/// touch stay closed each; when some part is open but all of them together are one closed surface
/// (a box split into groups), they become one part. Polygons (quads, n-gons) are cut into
/// triangles between their own corners, never at a corner that lies on a straight edge, so a
/// closed polygon mesh stays closed; faces with fewer than three distinct corners and zero-area
/// triangles are dropped (no other triangle is, however small). A closed part that is inside out
/// is turned outward. Scaled by options.unit and, with options.centre, centred on its bounding box.
/// OBJ, STL and other formats are read by assimp; PLY by graspd itself (a `.ply` file, or a file whose
/// name assimp does not know that begins with "ply"), because Debian 12's assimp hangs, allocates
/// without bound or misreads on some PLY files (docs/reliability.md, "Why graspd reads PLY itself").
/// Throws std::runtime_error naming the path: unreadable file (with assimp's or the PLY reader's
/// message, which says where), no triangles, or more than options.max_triangles.
TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options = {});

/// Triangles that cover the simple polygon with these corners (counter-clockwise seen from where
/// its normal points) without new vertices: ear clipping in the polygon's plane, each time at the
/// ear whose smallest angle is largest, so that no triangle has zero area while the polygon has
/// none. Indices into `corners`; a polygon that is not simple still gets n - 2 triangles.
std::vector<Eigen::Vector3i> triangulate_polygon(const std::vector<Eigen::Vector3f>& corners);

}  // namespace graspd::sim
