#include "graspd/datagen/image_labels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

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
  out.quality = cv::Mat1f(size, 0.0f);
  out.turn0 = cv::Mat4f(size, cv::Vec4f(0, 0, 0, 0));
  out.clear_turns = cv::Mat1i(size, 0);
  out.turns = rotations;
  if (rotations <= 0 || rotations > 32) throw std::invalid_argument("project_labels: 1 to 32 rotations");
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
    // x from the visible contact: for the second contact the frame turned 180 deg about z, in
    // which the turns about x run the other way (Rx(a) Rz(pi) = Rz(pi) Rx(-a)).
    const Eigen::Matrix3d half_turn = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Matrix3d R = T_camera_world.linear() * T_wg.linear();
    Eigen::Matrix3d R0 = T_camera_world.linear() * hinge_pose(g.grasp, T_wo, 0, rotations).linear();
    if (second) {
      R = R * half_turn;
      R0 = R0 * half_turn;
    }
    uint32_t clear = 0;
    for (int j = 0; j < rotations; ++j) {
      const int k = second ? (rotations - j) % rotations : j;
      if (g.hinges.clear[static_cast<size_t>(k)]) clear |= 1u << static_cast<unsigned>(j);
    }
    const Eigen::Quaterniond q(R), q0(R0);
    out.turn0(v, u) = cv::Vec4f(static_cast<float>(q0.w()), static_cast<float>(q0.x()), static_cast<float>(q0.y()),
                                static_cast<float>(q0.z()));
    out.clear_turns(v, u) = static_cast<int32_t>(clear);
    label = static_cast<uint8_t>(PixelLabel::Positive);
    best_alignment(v, u) = static_cast<float>(alignment);
    out.orientation(v, u) = cv::Vec4f(static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                                      static_cast<float>(q.z()));
    out.width(v, u) = static_cast<float>(g.grasp.width);
    out.quality(v, u) = static_cast<float>(g.grasp.quality);
  }
  // No loss where the network sees no usable depth.
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const float d = input_depth(v, u);
      if (!std::isfinite(d) || d < cfg.min_depth || d > cfg.max_depth) {
        out.label(v, u) = static_cast<uint8_t>(PixelLabel::Unlabelled);
        out.orientation(v, u) = cv::Vec4f(0, 0, 0, 0);
        out.width(v, u) = 0;
        out.quality(v, u) = 0;
        out.turn0(v, u) = cv::Vec4f(0, 0, 0, 0);
        out.clear_turns(v, u) = 0;
      }
      out.positives += out.label(v, u) == static_cast<uint8_t>(PixelLabel::Positive);
    }
  }
  return out;
}

cv::Mat3b draw_labels(const cv::Mat1f& input_depth, const ImageLabels& labels, const PinholeCamera& camera,
                      int glyphs) {
  if (input_depth.size() != labels.label.size()) throw std::invalid_argument("draw_labels: depth and labels differ in size");
  cv::Mat3b out(input_depth.size());
  double lo = 0, hi = 0;
  cv::Mat1b valid = (input_depth == input_depth);  // not NaN
  cv::minMaxLoc(input_depth, &lo, &hi, nullptr, nullptr, valid);
  const double span = std::max(hi - lo, 1e-6);
  std::vector<cv::Point> positives;
  for (int v = 0; v < out.rows; ++v) {
    for (int u = 0; u < out.cols; ++u) {
      const float d = input_depth(v, u);
      const uint8_t grey = std::isfinite(d) ? cv::saturate_cast<uint8_t>(60 + 180 * (hi - d) / span) : 0;
      cv::Vec3b c(grey, grey, grey);
      const auto label = static_cast<PixelLabel>(labels.label(v, u));
      if (label == PixelLabel::Negative) c = cv::Vec3b(c[0] / 2, c[1] / 2, cv::saturate_cast<uint8_t>(c[2] / 2 + 110));
      if (label == PixelLabel::Positive) positives.emplace_back(u, v);
      out(v, u) = c;
    }
  }
  const std::size_t step = positives.empty() || glyphs <= 0 ? 1 : std::max<std::size_t>(1, positives.size() / glyphs);
  for (std::size_t i = 0; glyphs > 0 && i < positives.size(); i += step) {
    const cv::Point p = positives[i];
    const cv::Vec4f q = labels.orientation(p);
    const Eigen::Matrix3d R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    const Eigen::Vector3d contact = camera.deproject(p.x, p.y, input_depth(p));
    if (!std::isfinite(contact.z())) continue;
    const auto pixel = [&](const Eigen::Vector3d& x) {
      const Eigen::Vector2d uv = camera.project(x);
      return cv::Point(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
    };
    cv::line(out, p, pixel(contact + labels.width(p) * R.col(0)), cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    cv::line(out, p, pixel(contact - 0.03 * R.col(2)), cv::Scalar(255, 120, 0), 1, cv::LINE_AA);
  }
  // The dots last, over the glyphs.
  for (const cv::Point& p : positives) {
    const double q = std::clamp((labels.quality(p) - 0.5) / 0.5, 0.0, 1.0);
    cv::circle(out, p, 2, cv::Scalar(0, 255, 255 * (1 - q)), cv::FILLED);  // BGR: yellow -> green
  }
  return out;
}

}  // namespace graspd::datagen
