#pragma once
/// @file
/// Triangle meshes and the procedural object shapes of the simulation (metres, object frame at
/// the centre of the shape's bounding box, z up).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace graspd::sim {

/// An indexed triangle mesh, counter-clockwise faces seen from outside.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;

  /// Axis-aligned bounds of the vertices.
  Eigen::AlignedBox3f bounds() const;
  /// Enclosed volume (divergence theorem; closed meshes only).
  double volume() const;
  /// The mesh with every vertex transformed.
  TriangleMesh transformed(const Eigen::Isometry3f& T) const;
};

/// A box of the given full size.
TriangleMesh make_box(const Eigen::Vector3f& size);
/// A capped cylinder about z; `segments` around.
TriangleMesh make_cylinder(float radius, float height, int segments = 32);
/// A superquadric with semi-axes (a, b, c) and shape exponents e1 (north-south) and e2
/// (east-west): e = 1 ellipsoid, e -> 0 box-like, e = 2 octahedron-like (Barr 1981).
TriangleMesh make_superquadric(const Eigen::Vector3f& semi_axes, float e1, float e2, int rings = 24, int segments = 32);
/// An ellipsoid (a sphere when all semi-axes are equal).
TriangleMesh make_ellipsoid(const Eigen::Vector3f& semi_axes, int rings = 24, int segments = 32);
/// A capsule about z: a cylinder of `height` between two hemispheres.
TriangleMesh make_capsule(float radius, float height, int rings = 12, int segments = 32);

}  // namespace graspd::sim
