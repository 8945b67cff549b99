#pragma once
/// @file
/// Tabletop scenes (thesis §4.4.1): a table, n objects (procedural, or from an ObjectCatalog:
/// objects.hpp) in a 30 x 30 cm workspace, and cameras on a sphere around the workspace centre;
/// domestic scenes (thesis algorithm 5.1) on furniture. Objects are dropped and settled in physics
/// (settle.hpp), half of them upright with random yaw and half with a random rotation.
/// Deterministic per seed.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "graspd/common/geometry.hpp"
#include "graspd/sim/depth_camera.hpp"
#include "graspd/sim/furniture.hpp"
#include "graspd/sim/mesh.hpp"
#include "graspd/sim/settle.hpp"

namespace graspd::sim {

class ObjectCatalog;

struct SceneObject {
  std::string shape;  ///< "box", "mug", "evolved_3", ... (ObjectCatalog::names()) or a mesh file's name
  TriangleMesh mesh;  ///< contact geometry in the object frame (bounding-box centre); parts: convex pieces
  TriangleMesh visual;  ///< what the camera sees, in the object frame; empty: mesh
  Eigen::Isometry3f T_world_object = Eigen::Isometry3f::Identity();
  uint16_t id = 0;    ///< instance id (2, 3, ...; 1 is the table or furniture)
  double mass = 0;      ///< kg; 0 = the trial's default (TrialConfig::object_mass)
  double friction = 0;  ///< static friction coefficient; 0 = the trial's default
};

/// How objects are placed on a support surface (thesis algorithm 5.1, lines 3-14).
struct PlacementOptions {
  /// Drop each object drop_height above the support and settle it in physics, rejecting and
  /// resampling those that keep moving, leave the workspace or intersect. false: objects are put
  /// with their lowest point on the support, no physics (fast; a rotated object may then stand
  /// on a corner).
  bool settle = true;
  double rotated_fraction = 0.5;   ///< share with a uniformly random rotation, the rest upright with random yaw (alg. 5.1 line 8)
  /// Footprints may overlap: an object is dropped above the objects under its footprint and
  /// settles onto them ("pile"); false keeps footprints apart ("packed").
  bool pile = false;
  double attempts_per_object = 2;  ///< placement attempts per object asked for (alg. 5.1 line 3: 2 n_o)
  SettleConfig settle_config;
  const ObjectCatalog* catalog = nullptr;  ///< where objects come from; nullptr: the procedural set
};

/// What placing objects took (summed over support surfaces).
struct PlacementStats {
  int requested = 0;       ///< objects asked for
  int placed = 0;          ///< objects in the scene
  int attempts = 0;        ///< placement attempts, rejected ones included
  int no_room = 0;         ///< attempts without a free spot in 100 samples
  int moving = 0;          ///< rejected: still moving at the end of the settling time
  int left_workspace = 0;  ///< rejected: centre outside the workspace, or fell below the support
  int intersecting = 0;    ///< rejected: intersects another object or the furniture
  double settle_wall_time_s = 0;  ///< s of wall time spent settling

  PlacementStats& operator+=(const PlacementStats& other);
};

struct TabletopScene {
  TriangleMesh table;
  Eigen::Isometry3f T_world_table = Eigen::Isometry3f::Identity();
  double table_height = 0.72;                  ///< m, top surface
  Eigen::Vector3d workspace_centre{0.6, 0, 0.72};
  double workspace_size = 0.30;                ///< m, square
  std::vector<SceneObject> objects;
  PlacementStats placement;

  /// A ray-cast scene of the table and every object.
  RayCastScene ray_cast_scene() const;
};

/// Where a mobile robot stands to grasp on the table: its base frame (x ahead, z up) on
/// the floor in front of the table's near edge (towards -x), facing the workspace, a base of
/// `radius` keeping `clearance` from the edge.
Eigen::Isometry3d robot_base_pose(const TabletopScene& scene, double radius, double clearance = 0.05);
/// The same on the side of the table a camera looks from: at the edge through which the horizontal
/// line from the workspace centre to the camera leaves the table, square to that edge and in front
/// of the centre, the base `clearance` off it (the thesis's camera around the workspace, carried by
/// a robot that drives up to the table as close as it can, as a mobile manipulator does: standing
/// on that line instead put a diagonal's workspace up to 1.1 m away, beyond the arm).
Eigen::Isometry3d robot_base_pose(const TabletopScene& scene, const Eigen::Isometry3d& T_world_camera, double radius,
                                  double clearance = 0.05);

/// A random procedural object that fits the 8 cm gripper in at least one direction:
/// ObjectCatalog::procedural().draw(rng) (objects.hpp).
SceneObject random_object(std::mt19937_64& rng);

/// Up to n random objects on a support surface (thesis alg. 5.1 lines 3-14): each upright with
/// random yaw or, with options.rotated_fraction, randomly rotated; its footprint (from the rotated
/// bounds) clear of the others and of `occupied` (centre, radius; extended with the new ones)
/// unless options.pile; lower than the surface's clearance; dropped and settled on the surface
/// among the objects placed before it and checked against `furniture` (world-frame meshes) when
/// options.settle. Rejected objects are resampled within options.attempts_per_object x n
/// attempts. Objects come from options.catalog (nullptr: the procedural set). Ids from first_id
/// on. `stats`, when given, is added to.
std::vector<SceneObject> place_objects(const SupportSurface& surface, int n, uint16_t first_id, std::mt19937_64& rng,
                                       std::vector<std::pair<Eigen::Vector2f, float>>& occupied,
                                       const std::vector<TriangleMesh>& furniture = {},
                                       const PlacementOptions& options = {}, PlacementStats* stats = nullptr);

/// A table with n objects in the workspace (packed, or piled with options.pile).
TabletopScene make_tabletop_scene(int objects, uint64_t seed, const PlacementOptions& options = {});

/// A domestic scene (thesis algorithm 5.1): one random piece of furniture and Poisson(area /
/// 0.16 m^2) objects (clipped to [1, 100]) over its support surfaces in proportion to their area.
struct DomesticScene {
  Furniture furniture;
  std::vector<SceneObject> objects;
  std::vector<size_t> support_of;  ///< per object, the index of its support surface
  PlacementStats placement;        ///< placement.requested is the sampled number of objects
  RayCastScene ray_cast_scene() const;
};
DomesticScene make_domestic_scene(uint64_t seed, const PlacementOptions& options = {});

/// A camera pose on a sphere around `target`: distance d, polar angle phi from the vertical,
/// azimuth theta; optical frame (x right, y down, z towards the target).
Eigen::Isometry3d camera_on_sphere(const Eigen::Vector3d& target, double d, double phi, double theta);

/// The thesis's simulated camera (640x480, fx 620.3, fy 620.7, cx 331.3, cy 235.2).
PinholeCamera thesis_camera();

}  // namespace graspd::sim
