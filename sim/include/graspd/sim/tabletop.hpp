#pragma once
/// @file
/// Tabletop scenes (thesis §4.4.1): a table, n objects (procedural, or from an ObjectCatalog:
/// objects.hpp) standing in a 30 x 30 cm workspace, and cameras on a sphere around the workspace
/// centre. Deterministic per seed.
/// Objects are placed upright on the table without overlap (settling in physics arrives with the
/// Simbody mock robot).

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "graspd/common/geometry.hpp"
#include "graspd/sim/depth_camera.hpp"
#include "graspd/sim/furniture.hpp"
#include "graspd/sim/mesh.hpp"

namespace graspd::sim {

class ObjectCatalog;

struct SceneObject {
  std::string shape;  ///< "box", "mug", "evolved_3", ... (ObjectCatalog::names()) or a mesh file's name
  TriangleMesh mesh;  ///< in the object frame (bounding-box centre)
  Eigen::Isometry3f T_world_object = Eigen::Isometry3f::Identity();
  uint16_t id = 0;    ///< instance id (2, 3, ...; 1 is the table or furniture)
  double mass = 0;      ///< kg; 0 = the trial's default (TrialConfig::object_mass)
  double friction = 0;  ///< static friction coefficient; 0 = the trial's default
};

struct TabletopScene {
  TriangleMesh table;
  Eigen::Isometry3f T_world_table = Eigen::Isometry3f::Identity();
  double table_height = 0.72;                  ///< m, top surface
  Eigen::Vector3d workspace_centre{0.6, 0, 0.72};
  double workspace_size = 0.30;                ///< m, square
  std::vector<SceneObject> objects;

  /// A ray-cast scene of the table and every object.
  RayCastScene ray_cast_scene() const;
};

/// A random procedural object that fits the 8 cm gripper in at least one direction:
/// ObjectCatalog::procedural().draw(rng) (objects.hpp).
SceneObject random_object(std::mt19937_64& rng);

/// Up to n random objects standing upright on a support surface with random yaw, not
/// overlapping each other or `occupied` footprints (centre, radius; extended with the new ones),
/// lower than the surface's clearance; ids from first_id on. Objects come from `catalog`
/// (nullptr: the procedural one).
std::vector<SceneObject> place_objects(const SupportSurface& surface, int n, uint16_t first_id, std::mt19937_64& rng,
                                       std::vector<std::pair<Eigen::Vector2f, float>>& occupied,
                                       const ObjectCatalog* catalog = nullptr);

/// A table with n objects from `catalog` (nullptr: procedural) standing in the workspace
/// without overlap.
TabletopScene make_tabletop_scene(int objects, uint64_t seed, const ObjectCatalog* catalog = nullptr);

/// A domestic scene (thesis algorithm 5.1, objects upright): one random piece of furniture and
/// Poisson(area / 0.16 m^2) objects (clipped to [1, 100]) from `catalog` (nullptr: procedural)
/// over its support surfaces.
struct DomesticScene {
  Furniture furniture;
  std::vector<SceneObject> objects;
  std::vector<size_t> support_of;  ///< per object, the index of its support surface
  RayCastScene ray_cast_scene() const;
};
DomesticScene make_domestic_scene(uint64_t seed, const ObjectCatalog* catalog = nullptr);

/// A camera pose on a sphere around `target`: distance d, polar angle phi from the vertical,
/// azimuth theta; optical frame (x right, y down, z towards the target).
Eigen::Isometry3d camera_on_sphere(const Eigen::Vector3d& target, double d, double phi, double theta);

/// The thesis's simulated camera (640x480, fx 620.3, fy 620.7, cx 331.3, cy 235.2).
PinholeCamera thesis_camera();

}  // namespace graspd::sim
