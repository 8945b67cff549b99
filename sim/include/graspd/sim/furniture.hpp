#pragma once
/// @file
/// Procedural furniture for domestic scenes (thesis §5.2): tables, shelves/cupboards and
/// sideboards, each as world-frame boxes with the support surfaces objects may stand on and the
/// footprint a robot must stay clear of. Deterministic per random engine state.

#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspd/sim/mesh.hpp"

namespace graspd::sim {

/// A horizontal rectangle objects can stand on (a workspace).
struct SupportSurface {
  Eigen::Vector3d centre;   ///< on the surface, world frame
  Eigen::Vector2d size;     ///< along the furniture's local x and y
  double yaw = 0;           ///< of the furniture
  double clearance = 2.0;   ///< m of free height above (the next shelf board)
  double area() const { return size.x() * size.y(); }
};

struct Furniture {
  std::string kind;                   ///< "table", "round_table", "shelf", "sideboard"
  std::vector<TriangleMesh> parts;    ///< world-frame meshes (top, legs, boards, walls)
  std::vector<SupportSurface> supports;
  Eigen::AlignedBox2d footprint;      ///< world x-y bounds
  bool against_wall = false;          ///< shelves and sideboards stand at a wall (behind +y local)
};

/// A rectangular table (0.4-1.1 m high, four legs) at the origin with random yaw.
Furniture make_table(std::mt19937_64& rng);
/// A round table approximated by a 24-sided top on a central column.
Furniture make_round_table(std::mt19937_64& rng);
/// A shelf or cupboard: 2-6 boards, side walls and a back panel, up to 2 m high.
Furniture make_shelf(std::mt19937_64& rng);
/// A low sideboard (0.6-0.9 m) with a top and one inner board.
Furniture make_sideboard(std::mt19937_64& rng);
/// One of the above, uniformly.
Furniture make_random_furniture(std::mt19937_64& rng);

/// A camera pose as a robot would hold it (§5.2.2): height 1.0-1.55 m, standing 0.1-1.0 m from the
/// footprint on the open side (never behind a wall), looking at a random point of the dilated
/// footprint between the support height -0.05 and +0.2 m. Optical frame, world coordinates.
Eigen::Isometry3d robot_camera_pose(const Furniture& furniture, const SupportSurface& target, std::mt19937_64& rng);

}  // namespace graspd::sim
