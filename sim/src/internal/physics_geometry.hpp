#pragma once
/// @file
/// Conversions from graspd's meshes and Eigen poses to Simbody and FCL, shared by the grasp
/// trials and the scene settling. Private to graspd_sim: the public headers stay free of Simbody
/// and FCL.

#include <memory>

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

/// An elastic-foundation contact mesh of `mesh` (its own frame).
SimTK::ContactGeometry::TriangleMesh contact_mesh(const TriangleMesh& mesh);

/// An FCL bounding-volume hierarchy of `mesh` (its own frame).
std::shared_ptr<FclMesh> fcl_mesh(const TriangleMesh& mesh);

}  // namespace graspd::sim::internal
