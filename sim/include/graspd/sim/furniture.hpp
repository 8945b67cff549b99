#pragma once
/// @file
/// Procedural furniture for domestic scenes (thesis §5.2): tables, shelves/cupboards and
/// sideboards, each as world-frame boxes with the support surfaces objects may stand on and the
/// footprint a robot must stay clear of. Deterministic per random engine state.

#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspd/common/geometry.hpp"  // distance_to_outline, for footprint_outline's outline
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

/// A room wall: the vertical plane through `point` with the horizontal unit `normal` into the room.
struct WallPlane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  /// Signed distance of p from the wall, positive on the room side.
  double distance(const Eigen::Vector3d& p) const { return normal.dot(p - point); }
};

struct Furniture {
  std::string kind;                   ///< "table", "round_table", "shelf", "sideboard"
  std::vector<TriangleMesh> parts;    ///< world-frame meshes (top, legs, boards, walls)
  std::vector<SupportSurface> supports;
  Eigen::AlignedBox2d footprint;      ///< world x-y bounds
  bool against_wall = false;          ///< shelves and sideboards stand at a wall (behind +y local)
  std::vector<WallPlane> walls;       ///< the room walls near the furniture (one behind it when against_wall)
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

/// The camera sampling spaces of thesis §5.2.2 (defaults: the thesis's values).
struct RobotCameraRanges {
  double min_height = 1.0, max_height = 1.55;  ///< m, camera height (PAL TIAGo's range)
  double min_distance = 0.1, max_distance = 1.0;  ///< m, camera to the furniture's footprint
  double min_wall_distance = 0.3;  ///< m, camera to every wall
  double look_dilation = 0.05;     ///< m, the look-to region is the support dilated by this
  double look_below = 0.05, look_above = 0.2;  ///< m, look-to heights around the support
};

/// A camera pose as a robot would hold it (§5.2.2), optical frame in world coordinates: a
/// position uniform over the region min_distance-max_distance from the footprint (the convex hull
/// of the furniture's parts, which is exact for its convex furniture), at least min_wall_distance
/// from every wall and in front of the furniture (further from each wall than any of its parts:
/// beside a shelf a camera sees only its side panel), at a uniform height; looking at a uniform
/// point of `target` dilated by look_dilation, from look_below under to look_above over its
/// height. Throws std::runtime_error when no position is found in 10,000 samples.
Eigen::Isometry3d robot_camera_pose(const Furniture& furniture, const SupportSurface& target, std::mt19937_64& rng,
                                    const RobotCameraRanges& ranges = {});

/// Where a mobile robot stands to grasp what a camera at T_world_camera looks at: its
/// base frame (x ahead, z up) on the floor on the camera's horizontal line of sight, facing along
/// it, as close to the furniture as a base of `radius` can come keeping `clearance` from its
/// footprint and from every wall.
Eigen::Isometry3d robot_base_pose(const Furniture& furniture, const Eigen::Isometry3d& T_world_camera, double radius,
                                  double clearance = 0.05);

/// The convex hull of the furniture's parts seen from above, counter-clockwise.
std::vector<Eigen::Vector2d> footprint_outline(const Furniture& furniture);

}  // namespace graspd::sim
