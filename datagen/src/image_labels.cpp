#include "graspd/datagen/image_labels.hpp"

#include <cmath>
#include <stdexcept>

namespace graspd::datagen {

ImageLabels project_labels(const SceneLabels& labels, const std::vector<sim::SceneObject>& objects,
                           const sim::RayCastScene& rays, const sim::DepthImage& rendered, const cv::Mat1f& input_depth,
                           const PinholeCamera& camera, const Eigen::Isometry3d& T_world_camera, int rotations,
                           const ImageLabelConfig& cfg) {
  const cv::Size size(camera.width, camera.height);
  if (rendered.depth.size() != size || rendered.mask.size() != size || input_depth.size() != size) {
    throw std::invalid_argument("project_labels: the images do not match the camera");
  }
  ImageLabels out;
  out.label = cv::Mat1b(size, static_cast<uint8_t>(PixelLabel::Unlabelled));
  out.orientation = cv::Mat4f(size, cv::Vec4f(0, 0, 0, 0));
  out.width = cv::Mat1f(size, 0.0f);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      if (rendered.mask(v, u) == 1) out.label(v, u) = static_cast<uint8_t>(PixelLabel::Negative);
    }
  }
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  const Eigen::Vector3d eye = T_world_camera.translation(), optical_axis = T_world_camera.linear().col(2);
  cv::Mat1f best_alignment(size, -2.0f);  // of the positive written at each pixel
  for (const LabelledGrasp& g : labels.grasps) {
    if (g.object >= objects.size()) throw std::out_of_range("project_labels: a grasp's object is not in the scene");
    const sim::SceneObject& object = objects[g.object];
    const Eigen::Isometry3d T_wo = object.T_world_object.cast<double>();
    // The visible contact is the one nearer the camera.
    const Eigen::Vector3d c0 = T_wo * g.grasp.contacts[0], c1 = T_wo * g.grasp.contacts[1];
    const bool second = (c1 - eye).norm() < (c0 - eye).norm();
    const Eigen::Vector3d contact = second ? c1 : c0;
    const Eigen::Vector3d p = T_camera_world * contact;
    if (p.z() <= 0) continue;
    const Eigen::Vector2d uv = camera.project(p);
    const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
    if (!camera.contains(u, v)) continue;
    // Visible: its pixel deprojects to it (no aliasing across an edge) and nothing else is in the way.
    const float z = rendered.depth(v, u);
    if (!std::isfinite(z) || (camera.deproject(u, v, z) - p).norm() > cfg.max_aliasing) continue;
    uint16_t id = 0;
    if (rays.cast(eye, (contact - eye).normalized(), &id) < 0 || id != object.id) continue;
    ++out.visible;
    auto& label = out.label(v, u);
    if (!g.positive()) {
      if (label != static_cast<uint8_t>(PixelLabel::Positive)) label = static_cast<uint8_t>(PixelLabel::Negative);
      continue;
    }
    // The clear orientation whose approach is nearest the optical axis.
    Eigen::Isometry3d T_wg;
    double alignment = -2;
    for (const int k : g.hinges.orientations) {
      const Eigen::Isometry3d T = hinge_pose(g.grasp, T_wo, k, rotations);
      const double a = T.linear().col(2).dot(optical_axis);
      if (a > alignment) {
        alignment = a;
        T_wg = T;
      }
    }
    if (label == static_cast<uint8_t>(PixelLabel::Positive) && alignment <= best_alignment(v, u)) continue;
    Eigen::Matrix3d R = T_camera_world.linear() * T_wg.linear();
    if (second) R = R * Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Quaterniond q(R);
    label = static_cast<uint8_t>(PixelLabel::Positive);
    best_alignment(v, u) = static_cast<float>(alignment);
    out.orientation(v, u) = cv::Vec4f(static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                                      static_cast<float>(q.z()));
    out.width(v, u) = static_cast<float>(g.grasp.width);
  }
  // No loss where the network sees no usable depth.
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const float d = input_depth(v, u);
      if (!std::isfinite(d) || d < cfg.min_depth || d > cfg.max_depth) {
        out.label(v, u) = static_cast<uint8_t>(PixelLabel::Unlabelled);
        out.orientation(v, u) = cv::Vec4f(0, 0, 0, 0);
        out.width(v, u) = 0;
      }
      out.positives += out.label(v, u) == static_cast<uint8_t>(PixelLabel::Positive);
    }
  }
  return out;
}

}  // namespace graspd::datagen
