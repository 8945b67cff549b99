#pragma once
/// @file
/// Triangle meshes and the procedural object shapes of the simulation (metres, object frame at
/// the centre of the shape's bounding box, z up): box, cylinder, superquadric, ellipsoid/sphere,
/// capsule, mug, bowl, L and T bars, and EGAD-like evolved blobs. Every shape is a closed,
/// outward-oriented solid without self-intersections, as Simbody's elastic-foundation contact
/// needs; its cost grows with the triangle count, so the defaults stay under ~400 triangles.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <tl/expected.hpp>

namespace graspd::sim {

/// An indexed triangle mesh, counter-clockwise faces seen from outside. It may be several parts
/// of one body (the convex parts of a convex decomposition): consecutive runs of triangles that
/// share no vertex with each other, each closed on its own.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
  /// The first triangle of every part after the first, ascending; empty: one part. Triangles
  /// appended later belong to the last part.
  std::vector<std::size_t> part_starts;

  /// How many parts the mesh has (1 for a mesh without part_starts, 0 when it has no triangles).
  std::size_t part_count() const;
  /// Part k as a mesh of its own (its vertices only, renumbered).
  TriangleMesh part(std::size_t k) const;
  /// Every part as a mesh of its own.
  std::vector<TriangleMesh> parts() const;
  /// Appends `other` as new parts (its vertices renumbered after this mesh's).
  void append_parts(const TriangleMesh& other);

  /// Axis-aligned bounds of the vertices.
  Eigen::AlignedBox3f bounds() const;
  /// Enclosed volume (divergence theorem; closed meshes only).
  double volume() const;
  /// The mesh with every vertex transformed.
  TriangleMesh transformed(const Eigen::Isometry3f& T) const;
  /// The mesh with every vertex scaled by s about the origin.
  TriangleMesh scaled(float s) const;
  /// The mesh translated so that its bounding-box centre is the origin (the object frame).
  TriangleMesh centred() const;
  /// True when every edge is shared by exactly two triangles that run it in opposite
  /// directions (closed and consistently oriented; says nothing about self-intersections). With
  /// parts that share no vertex, true exactly when every part is closed.
  bool is_closed() const;
  /// Directed edges without their reverse, or used more than once: 0 for a closed mesh.
  std::size_t open_edge_count() const;
};

/// The convex hull of the points as a closed, outward mesh of one part (incremental hull in
/// double precision; points within 1e-6 of the points' extent of a face count as on it). Empty when the
/// points span no volume (fewer than 4, or all on a plane).
TriangleMesh convex_hull(const std::vector<Eigen::Vector3f>& points);

/// A mesh made usable for the elastic-foundation contact, and what that took.
struct ContactMesh {
  TriangleMesh mesh;   ///< every part closed and outward
  std::string repair;  ///< what was done to the mesh, for the user; empty: used as it is
};

/// The mesh with every part closed: closed parts as they are; an open part (holes, or faces that
/// disagree in orientation) replaced by its convex hull, as the parts of a convex decomposition
/// are convex anyway; a part with no volume (flat) dropped. The error, a reason for the user, when
/// no part is left.
tl::expected<ContactMesh, std::string> closed_for_contact(const TriangleMesh& mesh);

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

/// A mug standing on z: a cylindrical cup of `radius` (outside) and `height` with walls `wall`
/// thick, a closed bottom `bottom` thick, the cavity open at the top, and a C-shaped handle on
/// the +x side reaching `handle_reach` out of the wall (handle bar: one segment wide, `wall`
/// thick along its path). One closed solid (genus 1); 300 triangles at the defaults.
TriangleMesh make_mug(float radius, float height, float wall, float bottom, float handle_reach, int segments = 16);

/// A bowl: a hemispherical shell of outer `radius` (the rim's radius) and walls `wall` thick, its
/// outer bottom cut flat at `height` below the rim so that it stands. Needs
/// radius - wall < height <= radius (the floor is height - radius + wall thick). `rings` latitude
/// steps on each of the outer and inner surfaces; 352 triangles at the defaults.
TriangleMesh make_bowl(float radius, float height, float wall, int rings = 5, int segments = 16);

/// A flat L: two bars `bar_width` wide, one along x and one along y, meeting in a corner, with
/// the outer extents `size` (x, y) and `thickness` along z. Faces are cut into a grid of cells no
/// longer than max_edge, so that a finger on a side meets contact samples (~200 triangles for a
/// 10 x 8 x 4 cm L).
TriangleMesh make_l_shape(const Eigen::Vector2f& size, float bar_width, float thickness, float max_edge = 0.02f);

/// A flat T: a bar `bar_width` wide along x over the full size.x() and a stem `bar_width` wide
/// from its middle along -y, the whole `size.y()` long; `thickness` along z; a grid as make_l_shape.
TriangleMesh make_t_shape(const Eigen::Vector2f& size, float bar_width, float thickness, float max_edge = 0.02f);

/// Shape-complexity levels of make_evolved (EGAD's seven levels, Morrison et al. 2020).
inline constexpr int kMaxEvolvedComplexity = 6;

/// An irregular blob in the spirit of EGAD's evolved objects: a subdivided icosahedron whose
/// radius is a random ellipsoid's times a sum of Gaussian lobes and dents. Complexity 0 is the
/// convex ellipsoid; each level adds two lobes/dents, deeper and narrower. Star-shaped about its
/// centre, so it never self-intersects. Deterministic per (complexity, seed); scaled so that its
/// largest bounding-box extent is `size`. 320 triangles at the default 2 subdivisions.
TriangleMesh make_evolved(int complexity, uint64_t seed, float size, int subdivisions = 2);

}  // namespace graspd::sim
