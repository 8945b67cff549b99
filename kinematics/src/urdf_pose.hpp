#pragma once
// Internal: a URDF pose as an Eigen isometry (chain.cpp and robot_geometry.cpp read URDF origins).

#include <Eigen/Geometry>
#include <urdf_model/pose.h>

namespace graspd::kinematics::internal {

inline Eigen::Isometry3d to_eigen(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

}  // namespace graspd::kinematics::internal
