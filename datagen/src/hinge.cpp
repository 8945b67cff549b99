#include "graspd/datagen/hinge.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace graspd::datagen {

Eigen::Isometry3d hinge_pose(const AntipodalGrasp& g, const Eigen::Isometry3d& T_world_object, int k, int n) {
  if (n <= 0) throw std::invalid_argument("hinge_pose: n must be > 0");
  const Eigen::Vector3d x = (T_world_object.linear() * g.axis).normalized();
  const Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
  Eigen::Vector3d z0 = down - down.dot(x) * x;  // most nearly straight down, across the axis
  if (z0.norm() < 1e-3) z0 = Eigen::Vector3d::UnitX() - x.x() * x;
  z0.normalize();
  const Eigen::Vector3d z = Eigen::AngleAxisd(2 * 3.14159265358979323846 * k / n, x) * z0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = T_world_object * g.centre();
  return T;
}

HingeLabel label_hinges(const sim::GraspClearance& clearance, std::size_t target, const AntipodalGrasp& g,
                        const Eigen::Isometry3d& T_world_object, int n) {
  if (n <= 0) throw std::invalid_argument("label_hinges: n must be > 0");
  HingeLabel label;
  for (int k = 0; k < n; ++k) {
    const auto verdict = clearance.check(target, hinge_pose(g, T_world_object, k, n));
    label.clear.push_back(verdict.clear);
    label.blocker.push_back(verdict.blocker);
  }
  // Runs of clear rotations, around the circle.
  struct Run {
    int length, middle;
  };
  std::vector<Run> runs;
  if (std::all_of(label.clear.begin(), label.clear.end(), [](bool c) { return c; })) {
    runs.push_back({n, 0});
  } else {
    for (int start = 0; start < n; ++start) {
      if (!label.clear[static_cast<std::size_t>(start)] || label.clear[static_cast<std::size_t>((start + n - 1) % n)]) {
        continue;  // not the first of a run
      }
      int length = 0;
      while (label.clear[static_cast<std::size_t>((start + length) % n)]) ++length;
      runs.push_back({length, (start + (length - 1) / 2) % n});
    }
  }
  const auto from_zero = [n](int k) { return std::min(k, n - k); };
  std::stable_sort(runs.begin(), runs.end(), [&](const Run& a, const Run& b) {
    return a.length != b.length ? a.length > b.length : from_zero(a.middle) < from_zero(b.middle);
  });
  for (const Run& r : runs) label.orientations.push_back(r.middle);
  return label;
}

}  // namespace graspd::datagen
