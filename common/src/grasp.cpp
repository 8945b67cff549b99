#include "graspd/common/grasp.hpp"

namespace graspd {

void GraspProposal::set_base_from_camera(const Eigen::Isometry3d& T_base_camera) {
  T_base_grasp = T_base_camera * T_camera_grasp;
  contact_base = T_base_camera * contact_camera;
}

}  // namespace graspd
