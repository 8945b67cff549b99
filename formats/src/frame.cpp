#include "graspd/formats/frame.hpp"

namespace graspd::formats {

CameraInfo camera_info(const PinholeCamera& camera, const Eigen::Isometry3d& T_base_camera) {
  CameraInfo info;
  info.width = camera.width;
  info.height = camera.height;
  info.k = camera.k();
  info.T_base_camera = T_base_camera;
  return info;
}

}  // namespace graspd::formats
