#pragma once
// Internal to the kinematics library: what chain.cpp and robot_geometry.cpp both need from a URDF.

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

/// The motion of a joint at position q, in the joint's frame: a slide along the (unit) axis, or a
/// turn about it.
inline Eigen::Isometry3d joint_motion(bool prismatic, const Eigen::Vector3d& axis, double q) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (prismatic) {
    M.translation() = q * axis;
  } else {
    M.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
  }
  return M;
}

}  // namespace graspd::kinematics::internal
