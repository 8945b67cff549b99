#include "graspd/inference/refinement.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace graspd::inference {
namespace {

/// The least-squares plane's normal (the covariance's smallest eigenvector) and the readings' RMS
/// distance from it.
struct PlaneFit {
  Eigen::Vector3d centre, normal;
  double rms = 0;
};

std::optional<PlaneFit> fit_plane(const std::vector<Eigen::Vector3d>& points, int min_points) {
  if (static_cast<int>(points.size()) < std::max(min_points, 3)) return std::nullopt;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : points) centre += p;
  centre /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - centre) * (p - centre).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (eig.info() != Eigen::Success) return std::nullopt;
  // The smallest of three must stand apart from the middle one: a line of readings has no plane.
  const Eigen::Vector3d values = eig.eigenvalues();
  if (!(values(1) > 4 * values(0))) return std::nullopt;
  return PlaneFit{centre, eig.eigenvectors().col(0), std::sqrt(std::max(values(0), 0.0) / points.size())};
}

}  // namespace

std::optional<SurfacePatch> fit_surface(const cv::Mat1f& depth, const PinholeCamera& camera, int u, int v,
                                        const Eigen::Vector3d& contact, double radius, double tolerance,
                                        int min_points) {
  if (!(contact.z() > 0)) return std::nullopt;
  const int r = std::clamp(static_cast<int>(std::ceil(camera.fx * radius / contact.z())), 2, 24);
  std::vector<Eigen::Vector3d> near, core;
  for (int vv = std::max(v - r, 0); vv <= std::min(v + r, depth.rows - 1); ++vv) {
    const float* row = depth[vv];
    for (int uu = std::max(u - r, 0); uu <= std::min(u + r, depth.cols - 1); ++uu) {
      if (!std::isfinite(row[uu])) continue;
      const Eigen::Vector3d p = camera.deproject(uu, vv, row[uu]);
      const double d2 = (p - contact).squaredNorm();
      if (d2 > radius * radius) continue;
      near.push_back(p);
      if (d2 <= 0.25 * radius * radius) core.push_back(p);
    }
  }
  // The plane of the readings nearest the contact first, then of every reading near it that lies
  // on that plane: a crease's other face, or a surface behind a silhouette, is left out.
  const auto first = fit_plane(core, std::max(3, min_points / 4));
  if (!first) return std::nullopt;
  std::vector<Eigen::Vector3d> inliers;
  for (const auto& p : near) {
    if (std::abs((p - first->centre).dot(first->normal)) <= tolerance) inliers.push_back(p);
  }
  const auto plane = fit_plane(inliers, min_points);
  if (!plane) return std::nullopt;
  Eigen::Vector3d n = plane->normal;
  if (n.dot(contact) > 0) n = -n;  // facing the camera, which is at the origin
  return SurfacePatch{n, static_cast<int>(inliers.size()), plane->rms};
}

std::optional<double> seen_far_side(const cv::Mat1f& depth, const PinholeCamera& camera,
                                    const Eigen::Vector3d& contact, const Eigen::Vector3d& axis, double max_width,
                                    double step, double tolerance) {
  // Two points in a row in front of the observed surface: one may be the depth's noise.
  int free_in_a_row = 0;
  for (double s = step; s <= max_width + 1e-9; s += step) {
    const Eigen::Vector3d p = contact + s * axis;
    if (!(p.z() > 0)) return std::nullopt;
    const Eigen::Vector2d uv = camera.project(p);
    const int pu = static_cast<int>(std::lround(uv.x())), pv = static_cast<int>(std::lround(uv.y()));
    if (pu < 0 || pv < 0 || pu >= depth.cols || pv >= depth.rows) return std::nullopt;
    const float observed = depth(pv, pu);
    // No reading there: nothing says the space is free (a reflection, a hole) or not.
    const bool seen_free = std::isfinite(observed) && p.z() < observed - tolerance;
    free_in_a_row = seen_free ? free_in_a_row + 1 : 0;
    if (free_in_a_row == 2) return s - step;
  }
  return std::nullopt;
}

std::optional<Refined> refine_grasp(const GraspProposal& grasp, const cv::Mat1f& depth, const PinholeCamera& camera,
                                    const RefineConfig& refine, double max_opening) {
  const Eigen::Matrix3d R = grasp.T_camera_grasp.linear();
  // The network's contact is good to its head's resolution, a few pixels: at an edge its pixel may
  // be on the other face. The contact taken is the surface point near it whose normal is the
  // nearest the network's closing axis.
  std::optional<SurfacePatch> surface;
  Eigen::Vector3d contact = grasp.contact_camera;
  int contact_u = grasp.u, contact_v = grasp.v;
  double best = -2;
  const int r = refine.search_radius_px, step = std::max(1, refine.search_step_px);
  for (int dv = -r; dv <= r; dv += step) {
    for (int du = -r; du <= r; du += step) {
      const int u = grasp.u + du, v = grasp.v + dv;
      if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows || !std::isfinite(depth(v, u))) continue;
      const Eigen::Vector3d p = camera.deproject(u, v, depth(v, u));
      if ((p - grasp.contact_camera).norm() > refine.search_distance) continue;  // another object
      const auto s = fit_surface(depth, camera, u, v, p, refine.normal_radius, refine.plane_tolerance,
                                 refine.min_points);
      if (!s || s->rms > refine.max_plane_rms) continue;  // a crease: two faces in one fit
      const double alignment = -s->normal.dot(R.col(0));
      if (alignment > best) {
        best = alignment;
        surface = s;
        contact = p;
        contact_u = u;
        contact_v = v;
      }
    }
  }
  if (!surface) return std::nullopt;
  // The closing axis runs from the visible contact into the object: against the outward normal.
  const Eigen::Vector3d x = -surface->normal;
  const double turn = std::acos(std::clamp(x.dot(R.col(0)), -1.0, 1.0));
  if (turn > refine.max_turn_deg * M_PI / 180.0) return std::nullopt;
  // The approach: the proposer's, made square to the new closing axis (the least turn about it).
  Eigen::Vector3d z = R.col(2) - R.col(2).dot(x) * x;
  if (z.norm() < 1e-6) return std::nullopt;  // the proposer approached along the new axis
  z.normalize();

  Refined out{grasp, turn};
  const auto far = seen_far_side(depth, camera, contact, x, max_opening, refine.step, refine.plane_tolerance);
  if (far && *far < refine.min_width) return std::nullopt;  // free right behind the contact
  if (far) out.grasp.width = *far;  // else the far side is hidden: the proposer's width stays
  out.grasp.u = contact_u;
  out.grasp.v = contact_v;
  out.grasp.contact_camera = contact;
  out.grasp.T_camera_grasp.linear() << x, z.cross(x), z;
  out.grasp.T_camera_grasp.translation() = contact + 0.5 * out.grasp.width * x;
  return out;
}

}  // namespace graspd::inference
