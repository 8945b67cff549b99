#include "internal/finger_contact.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "internal/physics_geometry.hpp"

namespace graspd::sim::internal {
namespace {

/// 0 at x <= 0, 1 at x >= 1, with zero first and second derivatives at both ends.
double smooth_step(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10 + x * (-15 + 6 * x));
}

}  // namespace

double stribeck_friction(double us, double ud, double v) {
  if (v >= 3) return ud;
  if (v >= 1) return us - (us - ud) * smooth_step(0.5 * (v - 1));
  return us * smooth_step(v);
}

SurfacePoints box_surface_points(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, double spacing) {
  SurfacePoints out;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const int na = std::max(1, static_cast<int>(std::ceil(size[a] / spacing)));
    const int nb = std::max(1, static_cast<int>(std::ceil(size[b] / spacing)));
    const double da = size[a] / na, db = size[b] / nb;
    for (const double side : {-1.0, 1.0}) {
      for (int i = 0; i < na; ++i) {
        for (int j = 0; j < nb; ++j) {
          Eigen::Vector3d p = centre;
          p[axis] += side * 0.5 * size[axis];
          p[a] += -0.5 * size[a] + (i + 0.5) * da;
          p[b] += -0.5 * size[b] + (j + 0.5) * db;
          out.points.push_back(to_simtk(p));
          out.areas.push_back(da * db);
        }
      }
    }
  }
  return out;
}

FingerContact::FingerContact(std::vector<Finger> fingers, std::vector<Object> objects, double spacing,
                             PointContactMaterial plane_material, double plane_z)
    : fingers_(std::move(fingers)), plane_material_(plane_material), plane_z_(plane_z) {
  for (const Finger& f : fingers_) finger_points_.push_back(box_surface_points(f.centre, f.size, spacing));
  for (Object& o : objects) {
    Target t{o.body, std::move(o.parts), {}, {}, o.material, spacing * spacing};
    for (const auto& v : o.mesh->vertices) {
      t.vertices.emplace_back(v.x(), v.y(), v.z());
      t.bounds.extend(v.cast<double>());
    }
    targets_.push_back(std::move(t));
  }
  geometry_.resize(fingers_.size() * targets_.size());
}

SimTK::Vec3 FingerContact::point_force(const PointContactMaterial& m, double area, double depth,
                                       const SimTK::UnitVec3& n, const SimTK::Vec3& v_rel) {
  const double vn = SimTK::dot(v_rel, n);  // > 0: separating
  const double fn = m.stiffness / m.thickness * area * depth * (1 - 1.5 * m.dissipation * vn);
  if (fn <= 0) return SimTK::Vec3(0);
  const SimTK::Vec3 vt = v_rel - vn * n;
  const double slip = vt.norm();
  SimTK::Vec3 force = fn * SimTK::Vec3(n);
  if (slip > 1e-12) {
    const double mu = stribeck_friction(m.static_friction, m.dynamic_friction, slip / m.transition_velocity);
    force -= (mu * fn / slip) * vt;
  }
  return force;
}

const FingerContact::PairGeometry& FingerContact::pair_geometry(const SimTK::State& s, std::size_t f,
                                                                 std::size_t t) const {
  const Finger& finger = fingers_[f];
  const Target& target = targets_[t];
  const SimTK::Transform X_OF = ~target.body.getBodyTransform(s) * finger.body.getBodyTransform(s);
  PairGeometry& g = geometry_[f * targets_.size() + t];
  const auto same = [](const SimTK::Transform& a, const SimTK::Transform& b) {
    return std::memcmp(&a.R(), &b.R(), sizeof(SimTK::Mat33)) == 0 &&
           std::memcmp(&a.p(), &b.p(), sizeof(SimTK::Vec3)) == 0;
  };
  if (g.valid && same(g.X_OF, X_OF)) return g;
  g.valid = true;
  g.X_OF = X_OF;
  g.points.clear();
  g.vertices.clear();
  // Broad phase: the finger box's bounding sphere against the object's bounding box.
  const SimTK::Vec3 c_O = X_OF * to_simtk(finger.centre);
  const double radius = 0.5 * finger.size.norm();
  if (target.bounds.exteriorDistance(Eigen::Vector3d(c_O[0], c_O[1], c_O[2])) > radius) return g;

  // Finger points inside the object: pushed out towards the nearest surface point.
  const SurfacePoints& pts = finger_points_[f];
  for (std::size_t k = 0; k < pts.points.size(); ++k) {
    const SimTK::Vec3 p_O = X_OF * pts.points[k];
    if (!target.bounds.contains(Eigen::Vector3d(p_O[0], p_O[1], p_O[2]))) continue;
    double depth = 0;
    SimTK::Vec3 out_O(0);
    for (const auto& part : target.parts) {
      bool inside = false;
      SimTK::UnitVec3 normal;
      const SimTK::Vec3 q = part.findNearestPoint(p_O, inside, normal);
      if (!inside) continue;
      const double d = (q - p_O).norm();
      if (d > depth) {
        depth = d;
        out_O = d > 1e-12 ? (q - p_O) / d : SimTK::Vec3(normal);
      }
    }
    if (depth > 0) g.points.push_back({k, p_O, out_O, depth});
  }
  // Object vertices inside the finger box (corners and edges between the finger's points):
  // pushed out through the nearest box face.
  const SimTK::Transform X_FO = ~X_OF;
  const Eigen::Vector3d half = 0.5 * finger.size;
  for (std::size_t i = 0; i < target.vertices.size(); ++i) {
    const SimTK::Vec3 v_F = X_FO * target.vertices[i];
    const Eigen::Vector3d local = Eigen::Vector3d(v_F[0], v_F[1], v_F[2]) - finger.centre;
    const Eigen::Vector3d room = half - local.cwiseAbs();
    if ((room.array() <= 0).any()) continue;
    int axis = 0;
    const double depth = room.minCoeff(&axis);
    SimTK::Vec3 n_F(0);
    n_F[axis] = local[axis] >= 0 ? 1 : -1;
    g.vertices.push_back({i, v_F, n_F, depth});
  }
  return g;
}

bool FingerContact::apply_pair(const SimTK::State& s, std::size_t f, std::size_t t,
                               SimTK::Vector_<SimTK::SpatialVec>* forces) const {
  const PairGeometry& g = pair_geometry(s, f, t);
  const bool touching = !g.points.empty() || !g.vertices.empty();
  if (!forces || !touching) return touching;
  const Finger& finger = fingers_[f];
  const Target& target = targets_[t];
  const SimTK::Rotation& R_GO = target.body.getBodyTransform(s).R();
  const SimTK::Rotation& R_GF = finger.body.getBodyTransform(s).R();
  const SurfacePoints& pts = finger_points_[f];
  for (const PointHit& h : g.points) {
    const SimTK::UnitVec3 n_G(R_GO * h.out_O);
    const SimTK::Vec3 v_rel = finger.body.findStationVelocityInGround(s, pts.points[h.point]) -
                              target.body.findStationVelocityInGround(s, h.p_O);
    const SimTK::Vec3 F = point_force(target.material, pts.areas[h.point], h.depth, n_G, v_rel);
    finger.body.applyForceToBodyPoint(s, pts.points[h.point], F, *forces);
    target.body.applyForceToBodyPoint(s, h.p_O, -F, *forces);
  }
  for (const VertexHit& h : g.vertices) {
    const SimTK::Vec3& v_O = target.vertices[h.vertex];
    const SimTK::UnitVec3 n_G(R_GF * h.n_F);
    const SimTK::Vec3 v_rel =
        target.body.findStationVelocityInGround(s, v_O) - finger.body.findStationVelocityInGround(s, h.v_F);
    const SimTK::Vec3 F = point_force(target.material, target.vertex_area, h.depth, n_G, v_rel);
    target.body.applyForceToBodyPoint(s, v_O, F, *forces);
    finger.body.applyForceToBodyPoint(s, h.v_F, -F, *forces);
  }
  return true;
}

bool FingerContact::apply_plane(const SimTK::State& s, std::size_t f, SimTK::Vector_<SimTK::SpatialVec>* forces) const {
  if (!std::isfinite(plane_z_)) return false;
  const Finger& finger = fingers_[f];
  const SimTK::Transform X_GF = finger.body.getBodyTransform(s);
  const SurfacePoints& pts = finger_points_[f];
  bool touching = false;
  for (std::size_t k = 0; k < pts.points.size(); ++k) {
    const double depth = plane_z_ - (X_GF * pts.points[k])[2];
    if (depth <= 0) continue;
    if (!forces) return true;  // counting: one touching point decides
    touching = true;
    const SimTK::Vec3 v = finger.body.findStationVelocityInGround(s, pts.points[k]);
    finger.body.applyForceToBodyPoint(s, pts.points[k], point_force(plane_material_, pts.areas[k], depth, SimTK::UnitVec3(SimTK::ZAxis), v),
                                      *forces);
  }
  return touching;
}

void FingerContact::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                              SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
  for (std::size_t f = 0; f < fingers_.size(); ++f) {
    for (std::size_t t = 0; t < targets_.size(); ++t) apply_pair(s, f, t, &body_forces);
    apply_plane(s, f, &body_forces);
  }
}

int FingerContact::count_touching_pairs(const SimTK::State& s) const {
  int n = 0;
  for (std::size_t f = 0; f < fingers_.size(); ++f) {
    for (std::size_t t = 0; t < targets_.size(); ++t) n += apply_pair(s, f, t, nullptr);
    n += apply_plane(s, f, nullptr);
  }
  return n;
}

}  // namespace graspd::sim::internal
