#include "graspd/common/grasp_wire.hpp"

namespace graspd {

graspd_v1_Pose pose_to_wire(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  graspd_v1_Pose p{};
  p.position = {T.translation().x(), T.translation().y(), T.translation().z()};
  p.orientation = {q.x(), q.y(), q.z(), q.w()};
  return p;
}

Eigen::Isometry3d pose_from_wire(const graspd_v1_Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

GraspProposal from_wire(const graspd_v1_Grasp& g) {
  GraspProposal out;
  out.T_base_grasp = pose_from_wire(g.pose_base);
  out.T_camera_grasp = pose_from_wire(g.pose_camera);
  out.contact_base = {g.contact_base.x, g.contact_base.y, g.contact_base.z};
  out.contact_camera = {g.contact_camera.x, g.contact_camera.y, g.contact_camera.z};
  out.width = g.width;
  out.confidence = g.confidence;
  out.u = static_cast<int>(g.pixel_u);
  out.v = static_cast<int>(g.pixel_v);
  out.collision_free = g.collision_free;
  return out;
}

graspd_v1_Grasp to_wire(const GraspProposal& g) {
  graspd_v1_Grasp out{};
  out.pose_base = pose_to_wire(g.T_base_grasp);
  out.pose_camera = pose_to_wire(g.T_camera_grasp);
  out.width = g.width;
  out.confidence = g.confidence;
  out.contact_base = {g.contact_base.x(), g.contact_base.y(), g.contact_base.z()};
  out.contact_camera = {g.contact_camera.x(), g.contact_camera.y(), g.contact_camera.z()};
  out.pixel_u = static_cast<uint32_t>(g.u);
  out.pixel_v = static_cast<uint32_t>(g.v);
  out.collision_free = g.collision_free;
  return out;
}

}  // namespace graspd
