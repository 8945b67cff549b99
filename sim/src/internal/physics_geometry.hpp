#pragma once
/// @file
/// Conversions from graspd's meshes and Eigen poses to Simbody and FCL, shared by the grasp
/// trials and the scene settling. Private to graspd_sim: the public headers stay free of Simbody
/// and FCL.

#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <Simbody.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>

#include "graspd/sim/mesh.hpp"

namespace graspd::sim::internal {

using FclMesh = fcl::BVHModel<fcl::OBBRSSd>;

inline SimTK::Vec3 to_simtk(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// A Simbody rotation from an (almost) orthonormal matrix; re-orthonormalised.
SimTK::Rotation to_simtk_rotation(const Eigen::Matrix3d& R);

/// A Simbody transform from an Eigen pose.
inline SimTK::Transform to_simtk(const Eigen::Isometry3d& T) {
  return {to_simtk_rotation(T.linear()), to_simtk(T.translation())};
}

/// The Eigen pose of a Simbody transform.
Eigen::Isometry3d from_simtk(const SimTK::Transform& X);

/// `mesh` with every triangle split uniformly (into k^2, the same k for all, shared edges split
/// alike so the mesh stays closed) until no edge is longer than `max_edge` m. Simbody's
/// half-space-mesh contact puts one spring at each face's centroid: a 12-triangle box resting on
/// an edge sinks in until face centroids touch (3 cm measured) unless its faces are small.
TriangleMesh refined(const TriangleMesh& mesh, double max_edge);

/// A Simbody system with compliant contact and gravity (-z, 9.81 m/s^2): the setup the grasp
/// trials and the settling share. Not movable: the subsystems refer to the system.
struct ContactWorld {
  explicit ContactWorld(double transition_velocity);
  ContactWorld(const ContactWorld&) = delete;
  ContactWorld& operator=(const ContactWorld&) = delete;

  /// Adds a horizontal half-space (solid below z = height) to Ground.
  void add_floor(double height, const SimTK::ContactSurface& surface);

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  SimTK::ContactTrackerSubsystem tracker;
  SimTK::CompliantContactSubsystem contact;
};

/// An elastic-foundation contact mesh of `mesh` (its own frame).
SimTK::ContactGeometry::TriangleMesh contact_mesh(const TriangleMesh& mesh);

/// One contact mesh per part of `mesh` (the convex pieces of a decomposition are each a contact
/// surface of their own on the same body: Simbody needs every mesh closed, and parts that touch
/// or overlap are not one closed surface), each refined to `max_edge` (0: as it is).
std::vector<SimTK::ContactGeometry::TriangleMesh> contact_meshes(const TriangleMesh& mesh, double max_edge = 0);

/// Whether two FCL geometries at their world poses overlap.
bool collide(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& T_world_a, const fcl::CollisionGeometryd& b,
             const Eigen::Isometry3d& T_world_b);

/// An FCL bounding-volume hierarchy of `mesh` (its own frame).
std::shared_ptr<FclMesh> fcl_mesh(const TriangleMesh& mesh);

}  // namespace graspd::sim::internal
