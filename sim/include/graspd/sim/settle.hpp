#pragma once
/// @file
/// Settling dropped objects in physics (thesis algorithm 5.1, lines 9-11): objects fall onto a
/// support surface, are simulated until they rest or a time limit passes, and are then judged:
/// still moving, off the workspace, fallen below the support or intersecting another object or
/// the furniture. Simbody (the physics) and FCL (the intersection tests) stay inside settle.cpp.
///
/// The support is a half-space at the support's height, not the furniture's board mesh: the
/// half-space-mesh contact is exact for a plane and costs one test per vertex, while a
/// 12-triangle board mesh gives the elastic foundation too few triangles for a resting contact
/// and mesh-mesh contact costs per triangle pair. The half-space does not end at the board's edge:
/// an object that slides off the workspace rectangle is rejected (`left_workspace`) instead of
/// falling, and furniture walls are not in the physics, only in the intersection test.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspd/sim/furniture.hpp"
#include "graspd/sim/mesh.hpp"

namespace graspd::sim {

struct SceneObject;  // tabletop.hpp, which includes this header for SettleConfig

/// Integrators for the settling simulation (measured in tests/unit/sim/test_settle.cpp).
enum class SettleIntegrator {
  CpodesBdf,         ///< CPodes BDF with Newton iterations, as the grasp trials
  RungeKuttaMerson,  ///< explicit, error-controlled
  SemiExplicitEuler2 ///< explicit, error-controlled, first order
};

/// Physics and acceptance parameters of settling. Contact material and integrator defaults are
/// those of the grasp trials (TrialConfig).
struct SettleConfig {
  double duration = 3.0;             ///< s, longest simulated time (alg. 5.1 line 10: "after 3.0 s")
  double max_linear_speed = 0.1;     ///< m/s, faster at the end = still moving (alg. 5.1 line 10)
  /// rad/s, faster at the end = still moving (not in the thesis: an object rocking on a rim can
  /// turn with a slow centre; 1 rad/s moves a point 5 cm off the centre at 0.05 m/s)
  double max_angular_speed = 1.0;
  /// s, the simulation stops early once every object has stayed below both speeds this long
  /// (resting contact is an equilibrium); 0 simulates the whole `duration`.
  double rest_time = 0.2;
  double sample_interval = 0.01;     ///< s, speeds are checked at this interval
  double drop_height = 0.01;         ///< m, an object's lowest point above the support when dropped (alg. 5.1 line 9)
  /// m, how far meshes may interpenetrate before they count as intersecting: the compliant
  /// contact rests objects slightly inside each other and the support (about 0.1-0.5 mm).
  double intersection_tolerance = 0.002;
  double support_tolerance = 0.005;  ///< m, a lowest point further below the support's height has fallen off
  double object_mass = 0.2;          ///< kg, for objects without their own mass
  double static_friction = 0.8;      ///< for objects without their own friction
  double dynamic_friction = 0.7;     ///< scaled with an object's own static friction
  double contact_stiffness = 1e6;    ///< Pa, elastic foundation
  double contact_dissipation = 0.9;  ///< s/m, Hunt-Crossley
  double contact_thickness = 0.01;   ///< m, elastic layer on every mesh (> 0)
  /// m, longest triangle edge of the contact meshes (objects are refined to it): the half-space
  /// contact springs sit at face centroids, so large faces let objects sink in on an edge.
  double contact_max_edge = 0.02;
  /// N m s/rad, damping of every free object's angular velocity. The compliant contact has no
  /// rolling resistance: without it a lying ellipsoid or capsule rocks at ~0.1 m/s for many
  /// seconds. Zero at rest, so resting poses do not change; 0 switches it off.
  double angular_damping = 2e-3;
  SettleIntegrator integrator = SettleIntegrator::CpodesBdf;
  double integrator_accuracy = 1e-2; ///< relative accuracy
  double max_step = 0.005;           ///< s, largest integrator step
  double transition_velocity = 3e-3; ///< m/s, stick-slip transition of the friction model

  /// What is wrong, one message per bad value; empty when usable.
  std::vector<std::string> validate() const;
};

/// What became of one settled object.
struct SettleOutcome {
  Eigen::Isometry3f T_world_object = Eigen::Isometry3f::Identity();  ///< final pose
  double linear_speed = 0;      ///< m/s of the object's centre at the end
  double angular_speed = 0;     ///< rad/s at the end
  bool moving = false;          ///< a speed above its SettleConfig limit at the end
  bool left_workspace = false;  ///< the centre ended outside the support rectangle
  bool below_support = false;   ///< the lowest point ended more than support_tolerance below the support
  bool intersects = false;      ///< intersects another object (settled or obstacle) or the furniture
  /// Resting on the support, inside the workspace, intersecting nothing.
  bool accepted() const { return !moving && !left_workspace && !below_support && !intersects; }
  /// "accepted", or the reasons for the rejection ("moving, intersects").
  std::string verdict() const;
};

/// The result of one settling simulation.
struct SettleReport {
  std::vector<SettleOutcome> objects;  ///< in the order of the settled objects
  double sim_time = 0;                 ///< s simulated (less than duration when all came to rest)
  double wall_time_s = 0;              ///< s of wall-clock time, intersection tests included
};

/// Drops `objects` from their current poses (at rest) onto `support`, all as free bodies of one
/// system so they can fall onto each other, with `obstacles` (objects already settled) welded
/// where they stand; simulates until all have rested for rest_time or `duration` has passed, then
/// judges every object. `furniture`: world-frame meshes no object may intersect (the support's
/// board included: objects rest on it within intersection_tolerance). Deterministic: the same
/// inputs give the same poses. Throws std::invalid_argument for an invalid config and
/// std::runtime_error when the integrator fails.
SettleReport settle_objects(const std::vector<SceneObject>& objects, const SupportSurface& support,
                            const std::vector<SceneObject>& obstacles, const std::vector<TriangleMesh>& furniture,
                            const SettleConfig& config);

/// Per object, whether its mesh interpenetrates another object's or one of the `furniture` meshes
/// (world frame) by more than `tolerance` m (FCL on meshes shrunk about their centres: by the
/// tolerance against furniture, by half of it each against another object).
std::vector<bool> find_intersecting(const std::vector<SceneObject>& objects, const std::vector<TriangleMesh>& furniture,
                                    double tolerance);

}  // namespace graspd::sim
