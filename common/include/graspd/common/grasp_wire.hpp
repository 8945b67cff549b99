#pragma once
/// @file
/// A grasp proposal and a pose to and from their wire types (idl/graspd.idl). Part of graspd_dds:
/// the algorithms use graspd/common/grasp.hpp alone.

#include <Eigen/Geometry>

#include "graspd/common/grasp.hpp"
#include "graspd/common/wire.hpp"

namespace graspd {

/// Wire <-> C++.
GraspProposal from_wire(const graspd_v1_Grasp& g);
graspd_v1_Grasp to_wire(const GraspProposal& g);
graspd_v1_Pose pose_to_wire(const Eigen::Isometry3d& T);
Eigen::Isometry3d pose_from_wire(const graspd_v1_Pose& p);

}  // namespace graspd
