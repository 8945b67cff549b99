#pragma once
/// @file
/// The grasp trial's finger-pad contact: a compliant point contact between points spread over
/// each finger's box and the objects' contact meshes, plus the objects' vertices against the
/// finger boxes, as one Simbody force. Private to graspd_sim.
///
/// Why not Simbody's mesh-mesh elastic foundation for the fingers: it tracks every pair of meshes
/// face by face at every realization (Simbody's contact geometry code, mostly those OBB walks,
/// was 60 % of a trial's time) and switches whole face springs on and off as face centroids cross the other
/// surface, so the implicit integrator rebuilds its Jacobian step after step. Here each finger
/// point asks the object mesh for its nearest surface point (one OBB query, only for points
/// inside the object's bounding box), and the force grows continuously from zero with the
/// penetration. The palm, the objects and the supports keep Simbody's contact.

#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <Simbody.h>

#include "graspd/sim/mesh.hpp"

namespace graspd::sim::internal {

/// Material of one contact, in the elastic-foundation terms of the rest of the trial.
struct PointContactMaterial {
  double stiffness = 1e6;        ///< Pa (pressure per unit strain)
  double thickness = 0.01;       ///< m, elastic layer: pressure = stiffness * depth / thickness
  double dissipation = 0.9;      ///< s/m, Hunt-Crossley: force *= 1 + 1.5 * dissipation * depth rate
  double static_friction = 0.8;
  double dynamic_friction = 0.7;
  double transition_velocity = 1e-2;  ///< m/s, slip speed at which static friction is reached
};

/// Friction coefficient at slip speed `v` (in units of the transition velocity): rises smoothly
/// (quintic step) from 0 to `us` at v = 1, falls smoothly to `ud` at v = 3, stays there.
double stribeck_friction(double us, double ud, double v);

/// Points on the surface of a box of `size` centred at `centre`: a grid on every face with cells
/// no larger than `spacing`, at the cell centres, each with the area of its cell.
struct SurfacePoints {
  std::vector<SimTK::Vec3> points;
  std::vector<double> areas;
};
SurfacePoints box_surface_points(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, double spacing);

class FingerContact : public SimTK::Force::Custom::Implementation {
 public:
  struct Finger {
    SimTK::MobilizedBody body;
    Eigen::Vector3d centre, size;  ///< the finger's box in the body frame
  };
  struct Object {
    SimTK::MobilizedBody body;     ///< free or welded
    const TriangleMesh* mesh;      ///< in the body frame (its vertices touch the fingers)
    /// The mesh's contact meshes (contact_meshes(), one per part): the fingers' points ask them
    /// for the nearest surface point.
    std::vector<SimTK::ContactGeometry::TriangleMesh> parts;
    PointContactMaterial material;
  };

  /// `spacing`: m between the contact points on the finger boxes. `plane_z`: a table top the
  /// fingers touch (solid below), or NaN for none.
  FingerContact(std::vector<Finger> fingers, std::vector<Object> objects, double spacing,
                PointContactMaterial plane_material, double plane_z);

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces, SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

  /// Finger-object and finger-table pairs with a force in `s` (realized to Velocity).
  int count_touching_pairs(const SimTK::State& s) const;

 private:
  struct Target {
    SimTK::MobilizedBody body;
    std::vector<SimTK::ContactGeometry::TriangleMesh> parts;
    std::vector<SimTK::Vec3> vertices;
    Eigen::AlignedBox3d bounds;  ///< in the body frame
    PointContactMaterial material;
    double vertex_area;          ///< m^2 each vertex stands for against a finger face
  };
  /// Where finger `f` and a target overlap at one relative pose: the geometric half of a pair's
  /// contact, which depends on positions only.
  struct PointHit {
    std::size_t point;  ///< index into the finger's points
    SimTK::Vec3 p_O;    ///< the point in the object frame
    SimTK::Vec3 out_O;  ///< unit direction that pushes it out of the object, object frame
    double depth;
  };
  struct VertexHit {
    std::size_t vertex;  ///< index into Target::vertices
    SimTK::Vec3 v_F;     ///< the vertex in the finger frame
    SimTK::Vec3 n_F;     ///< outward normal of the nearest finger box face, finger frame
    double depth;
  };
  struct PairGeometry {
    bool valid = false;
    SimTK::Transform X_OF;  ///< the finger in the object frame these hits were found at
    std::vector<PointHit> points;
    std::vector<VertexHit> vertices;
  };
  /// The overlap of finger `f` and target `t` at the pose of `s`. Kept per pair and reused while
  /// the pair's relative pose is bitwise the same: the integrator's finite-difference Jacobian
  /// perturbs one state at a time, and the columns of velocities and of other bodies' positions
  /// leave it unchanged (the nearest-point queries are most of this force's cost).
  const PairGeometry& pair_geometry(const SimTK::State& s, std::size_t f, std::size_t t) const;
  /// Adds the forces of finger `f` against target `t`; true when any point touches.
  bool apply_pair(const SimTK::State& s, std::size_t f, std::size_t t, SimTK::Vector_<SimTK::SpatialVec>* forces) const;
  bool apply_plane(const SimTK::State& s, std::size_t f, SimTK::Vector_<SimTK::SpatialVec>* forces) const;
  /// The force on the body that owns the penetrating point, which moves at `v_rel` relative to
  /// the other body there; `n` is the direction that pushes it out.
  static SimTK::Vec3 point_force(const PointContactMaterial& m, double area, double depth, const SimTK::UnitVec3& n,
                                 const SimTK::Vec3& v_rel);

  std::vector<Finger> fingers_;
  std::vector<SurfacePoints> finger_points_;  ///< per finger, in its body frame
  std::vector<Target> targets_;
  mutable std::vector<PairGeometry> geometry_;  ///< per (finger, target): f * targets_.size() + t
  PointContactMaterial plane_material_;
  double plane_z_;
};

}  // namespace graspd::sim::internal
