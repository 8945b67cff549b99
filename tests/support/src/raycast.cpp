#include "graspd/testing/raycast.hpp"

#include "graspd/sim/tabletop.hpp"

#include <cmath>
#include <limits>

namespace graspd::testing {

Shape Shape::box(const Eigen::Vector3d& size, const Eigen::Isometry3d& pose, int id) {
  Shape s;
  s.kind = Kind::Box;
  s.T_world_shape = pose;
  s.half_extents = 0.5 * size;
  s.id = id;
  return s;
}

Shape Shape::cylinder(double radius, double height, const Eigen::Isometry3d& pose, int id) {
  Shape s;
  s.kind = Kind::Cylinder;
  s.T_world_shape = pose;
  s.half_extents = Eigen::Vector3d(radius, radius, 0.5 * height);
  s.id = id;
  return s;
}

double Shape::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const {
  const Eigen::Isometry3d inv = T_world_shape.inverse();
  const Eigen::Vector3d o = inv * origin;
  const Eigen::Vector3d d = inv.linear() * dir;
  const Eigen::Vector3d& h = half_extents;
  if (kind == Kind::Box) {
    double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      if (std::abs(d[i]) < 1e-12) {
        if (std::abs(o[i]) > h[i]) return -1;
        continue;
      }
      double a = (-h[i] - o[i]) / d[i], b = (h[i] - o[i]) / d[i];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
      if (t0 > t1) return -1;
    }
    return t0 > 0 ? t0 : (t1 > 0 ? t1 : -1);
  }
  // Capped cylinder about local z: the side, then the caps.
  double best = -1;
  const auto consider = [&](double t) {
    if (t > 1e-9 && (best < 0 || t < best)) best = t;
  };
  const double r = h.x();
  const double A = d.x() * d.x() + d.y() * d.y();
  const double B = 2 * (o.x() * d.x() + o.y() * d.y());
  const double C = o.x() * o.x() + o.y() * o.y() - r * r;
  if (A > 1e-12) {
    const double disc = B * B - 4 * A * C;
    if (disc >= 0) {
      for (double s : {-1.0, 1.0}) {
        const double t = (-B + s * std::sqrt(disc)) / (2 * A);
        if (std::abs(o.z() + t * d.z()) <= h.z()) consider(t);
      }
    }
  }
  if (std::abs(d.z()) > 1e-12) {
    for (double zc : {-h.z(), h.z()}) {
      const double t = (zc - o.z()) / d.z();
      const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
      if (x * x + y * y <= r * r) consider(t);
    }
  }
  return best;
}

Scene Scene::table_with(const std::vector<Shape>& objects) {
  Scene s;
  Eigen::Isometry3d table = Eigen::Isometry3d::Identity();
  table.translation() = Eigen::Vector3d(0, 0, -0.025);
  s.shapes.push_back(Shape::box({1.2, 1.2, 0.05}, table, 1));
  s.shapes.insert(s.shapes.end(), objects.begin(), objects.end());
  return s;
}

PinholeCamera thesis_camera() { return sim::thesis_camera(); }

Eigen::Isometry3d look_at_sphere(const Eigen::Vector3d& target, double d, double phi, double theta) {
  return sim::camera_on_sphere(target, d, phi, theta);
}

Rendering render(const Scene& scene, const PinholeCamera& camera, const Eigen::Isometry3d& T_world_camera,
                 double max_range) {
  Rendering out;
  out.depth.create(camera.height, camera.width);
  out.mask = cv::Mat1w::zeros(camera.height, camera.width);
  const Eigen::Vector3d origin = T_world_camera.translation();
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      // Direction with unit z in the camera frame: the ray parameter is the depth.
      const Eigen::Vector3d d_camera((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
      const Eigen::Vector3d dir = T_world_camera.linear() * d_camera;
      double best = -1;
      int id = 0;
      for (const auto& s : scene.shapes) {
        const double t = s.intersect(origin, dir);
        if (t > 0 && (best < 0 || t < best)) {
          best = t;
          id = s.id;
        }
      }
      const bool hit = best > 0 && best <= max_range;
      out.depth(v, u) = hit ? static_cast<float>(best) : std::numeric_limits<float>::quiet_NaN();
      out.mask(v, u) = hit ? static_cast<uint16_t>(id) : 0;
    }
  }
  return out;
}

}  // namespace graspd::testing
