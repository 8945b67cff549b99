#include "graspd/common/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace graspd {

PinholeCamera PinholeCamera::from_k(int width, int height, const double* k) {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = k[0];
  c.cx = k[2];
  c.fy = k[4];
  c.cy = k[5];
  return c;
}

std::array<double, 9> PinholeCamera::k() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }

Eigen::Isometry3d isometry_from_row_major(const double* m16) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = m16[4 * r + c];
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = m.topLeftCorner<3, 3>();
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

void isometry_to_row_major(const Eigen::Isometry3d& T, double* m16) {
  const Eigen::Matrix4d m = T.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m16[4 * r + c] = m(r, c);
}

std::optional<std::string> rigid_transform_error(const Eigen::Matrix4d& m, double tol) {
  if (!m.allFinite()) return std::string("contains NaN or infinite values");
  const Eigen::Vector4d last = m.row(3);
  if ((last - Eigen::Vector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > tol) {
    return std::string("last row is not [0 0 0 1]");
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthogonality > tol) {
    std::ostringstream s;
    s << "rotation is not orthonormal (max |R^T R - I| = " << orthogonality << ")";
    return s.str();
  }
  if (R.determinant() < 0) return std::string("rotation is a reflection (det < 0)");
  return std::nullopt;
}

Eigen::Matrix3d rotation_from_xz(const Eigen::Vector3d& x, const Eigen::Vector3d& z) {
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

namespace {

/// > 0 when o, a, b turn counter-clockwise.
double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

}  // namespace

std::vector<Eigen::Vector2d> convex_hull_2d(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (points.size() < 3) return points;
  // The lower hull, then the upper one.
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

bool inside_outline(const std::vector<Eigen::Vector2d>& outline, const Eigen::Vector2d& p) {
  if (outline.size() < 3) return false;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    if (cross(outline[i], outline[(i + 1) % outline.size()], p) < 0) return false;
  }
  return true;
}

double distance_to_outline(const std::vector<Eigen::Vector2d>& outline, const Eigen::Vector2d& p) {
  if (inside_outline(outline, p)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Eigen::Vector2d& a = outline[i];
    const Eigen::Vector2d& b = outline[(i + 1) % outline.size()];
    const Eigen::Vector2d ab = b - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

}  // namespace graspd
