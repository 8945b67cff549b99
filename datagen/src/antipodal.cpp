#include "graspd/datagen/antipodal.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "graspd/sim/depth_camera.hpp"

namespace graspd::datagen {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Two unit vectors completing `a` (unit) to a right-handed orthonormal basis.
std::pair<Eigen::Vector3d, Eigen::Vector3d> orthonormal_basis(const Eigen::Vector3d& a) {
  const Eigen::Vector3d helper = std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = a.cross(helper).normalized();
  return {u, a.cross(u)};
}

/// The mesh as a ray-cast scene, and the radius of a sphere around `centre` that holds it.
struct Target {
  sim::RayCastScene scene;
  Eigen::Vector3d centre;
  double radius = 0;

  explicit Target(const sim::TriangleMesh& mesh) {
    scene.add(mesh, Eigen::Isometry3f::Identity(), 1);
    scene.commit();
    const Eigen::AlignedBox3f b = mesh.bounds();
    centre = b.center().cast<double>();
    radius = 0.5 * b.sizes().cast<double>().norm() + 0.01;
  }

  /// Closes the jaws along the line through `point` with direction `axis` (unit): the outermost
  /// surface points on either side, with outward normals; false when the line misses the mesh.
  bool close_jaws(const Eigen::Vector3d& point, const Eigen::Vector3d& axis, AntipodalGrasp& g) const {
    // Start each ray outside the bounding sphere: its first hit enters the mesh.
    const double reach = (point - centre).norm() + radius;
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d dir = side == 0 ? axis : Eigen::Vector3d(-axis);
      const Eigen::Vector3d origin = point - reach * dir;
      Eigen::Vector3d n;
      const double t = scene.cast(origin, dir, nullptr, &n);
      if (t < 0) return false;
      g.contacts[side] = origin + t * dir;
      g.normals[side] = n.dot(dir) > 0 ? Eigen::Vector3d(-n) : n;  // the entering side faces the ray
    }
    g.width = (g.contacts[1] - g.contacts[0]).dot(axis);
    g.axis = axis;
    return g.width > 0;
  }
};

}  // namespace

std::vector<std::string> AntipodalConfig::validate() const {
  std::vector<std::string> errors;
  const auto need = [&](bool ok, const std::string& what) {
    if (!ok) errors.push_back(what);
  };
  need(max_grasps > 0, "max_grasps must be > 0");
  need(max_contacts > 0, "max_contacts must be > 0");
  need(axes_per_contact > 0, "axes_per_contact must be > 0");
  need(std::isfinite(friction) && friction > 0, "friction must be > 0");
  need(perturbations > 0, "perturbations must be > 0");
  need(std::isfinite(sigma_translation) && sigma_translation >= 0, "sigma_translation must be >= 0");
  need(std::isfinite(sigma_rotation) && sigma_rotation >= 0, "sigma_rotation must be >= 0");
  need(std::isfinite(sigma_friction) && sigma_friction >= 0, "sigma_friction must be >= 0");
  need(min_quality >= 0 && min_quality <= 1, "min_quality must be in [0, 1]");
  need(std::isfinite(min_separation) && min_separation >= 0, "min_separation must be >= 0");
  return errors;
}

bool in_force_closure(const Eigen::Vector3d& c0, const Eigen::Vector3d& n0, const Eigen::Vector3d& c1,
                      const Eigen::Vector3d& n1, double mu) {
  const Eigen::Vector3d line = c1 - c0;
  const double length = line.norm();
  if (length <= 0 || mu <= 0) return false;
  const double cos_cone = 1 / std::sqrt(1 + mu * mu);  // cos(atan(mu))
  // The line from each contact to the other must lie in that contact's (inward) friction cone.
  return -n0.normalized().dot(line) >= cos_cone * length && n1.normalized().dot(line) >= cos_cone * length;
}

std::vector<AntipodalGrasp> sample_antipodal_grasps(const sim::TriangleMesh& mesh, const GripperConfig& gripper,
                                                    const AntipodalConfig& cfg, uint64_t seed) {
  if (const auto errors = cfg.validate(); !errors.empty()) {
    throw std::invalid_argument("sample_antipodal_grasps: " + errors.front());
  }
  if (mesh.triangles.empty()) throw std::invalid_argument("sample_antipodal_grasps: the mesh has no triangles");

  const Target target(mesh);
  std::vector<double> areas(mesh.triangles.size());
  for (std::size_t i = 0; i < areas.size(); ++i) {
    const auto& t = mesh.triangles[i];
    const Eigen::Vector3f e1 = mesh.vertices[t[1]] - mesh.vertices[t[0]], e2 = mesh.vertices[t[2]] - mesh.vertices[t[0]];
    areas[i] = 0.5 * e1.cross(e2).norm();
  }
  std::mt19937_64 rng(seed);
  std::discrete_distribution<std::size_t> pick_triangle(areas.begin(), areas.end());
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> normal(0, 1);

  const auto takeable = [&](const AntipodalGrasp& g) {
    return g.width >= gripper.min_closed_width && g.width <= gripper.max_opening;
  };
  // Robust force closure of the grasp along `axis` through `point`: the share of perturbed
  // closing lines and friction coefficients under which the jaws still hold it.
  const auto robust_quality = [&](const AntipodalGrasp& nominal) {
    const auto [u, v] = orthonormal_basis(nominal.axis);
    int held = 0;
    for (int k = 0; k < cfg.perturbations; ++k) {
      const Eigen::Vector3d tilt = cfg.sigma_rotation * (normal(rng) * u + normal(rng) * v);
      const Eigen::Vector3d axis = (nominal.axis + tilt).normalized();  // small-angle tilt
      const Eigen::Vector3d point =
          nominal.centre() + cfg.sigma_translation * (normal(rng) * u + normal(rng) * v);
      const double mu = cfg.friction * std::max(0.0, 1 + cfg.sigma_friction * normal(rng));
      AntipodalGrasp g;
      if (target.close_jaws(point, axis, g) && takeable(g) &&
          in_force_closure(g.contacts[0], g.normals[0], g.contacts[1], g.normals[1], mu)) {
        ++held;
      }
    }
    return static_cast<double>(held) / cfg.perturbations;
  };
  const auto far_from = [&](const AntipodalGrasp& g, const std::vector<AntipodalGrasp>& kept) {
    for (const auto& k : kept) {
      const double same = std::max((g.contacts[0] - k.contacts[0]).norm(), (g.contacts[1] - k.contacts[1]).norm());
      const double swapped = std::max((g.contacts[0] - k.contacts[1]).norm(), (g.contacts[1] - k.contacts[0]).norm());
      if (std::min(same, swapped) < cfg.min_separation) return false;
    }
    return true;
  };

  const double cos_cone = 1 / std::sqrt(1 + cfg.friction * cfg.friction);
  std::vector<AntipodalGrasp> kept;
  for (int c = 0; c < cfg.max_contacts && static_cast<int>(kept.size()) < cfg.max_grasps; ++c) {
    // A contact drawn uniformly over the surface.
    const auto& tri = mesh.triangles[pick_triangle(rng)];
    const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>(), b = mesh.vertices[tri[1]].cast<double>(),
                          d = mesh.vertices[tri[2]].cast<double>();
    const double r1 = std::sqrt(uniform(rng)), r2 = uniform(rng);
    const Eigen::Vector3d point = (1 - r1) * a + r1 * (1 - r2) * b + r1 * r2 * d;
    const Eigen::Vector3d face_normal = (b - a).cross(d - a);
    if (face_normal.norm() <= 0) continue;
    const Eigen::Vector3d inward = -face_normal.normalized();
    const auto [u, v] = orthonormal_basis(inward);
    // Candidate closing axes inside the friction cone, uniform over its solid angle; the best stays.
    AntipodalGrasp best;
    best.quality = -1;
    for (int k = 0; k < cfg.axes_per_contact; ++k) {
      const double cos_t = 1 - uniform(rng) * (1 - cos_cone), sin_t = std::sqrt(std::max(0.0, 1 - cos_t * cos_t));
      const double phi = 2 * kPi * uniform(rng);
      const Eigen::Vector3d axis = cos_t * inward + sin_t * (std::cos(phi) * u + std::sin(phi) * v);
      AntipodalGrasp g;
      if (!target.close_jaws(point, axis, g) || !takeable(g) ||
          !in_force_closure(g.contacts[0], g.normals[0], g.contacts[1], g.normals[1], cfg.friction)) {
        continue;  // antipodal as drawn, or not a candidate
      }
      g.quality = robust_quality(g);
      if (g.quality > best.quality) best = g;
    }
    if (best.quality >= cfg.min_quality && best.quality > 0 && far_from(best, kept)) kept.push_back(best);
  }
  std::stable_sort(kept.begin(), kept.end(),
                   [](const AntipodalGrasp& x, const AntipodalGrasp& y) { return x.quality > y.quality; });
  return kept;
}

}  // namespace graspd::datagen
