#pragma once
/// @file
/// The open gripper of the one model (graspd/common/gripper.hpp) as FCL boxes, and the scene's
/// static parts and objects as FCL geometry: what the grasp trial's pre-checks and the data
/// generator's clearance checks (graspd/sim/clearance.hpp) both test with. Private to graspd_sim.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fcl/geometry/shape/box.h>

#include "graspd/common/gripper.hpp"
#include "graspd/sim/tabletop.hpp"
#include "internal/physics_geometry.hpp"

namespace graspd::sim::internal {

/// m, sampling of the approach sweep from the pre-grasp pose to the grasp.
constexpr double kApproachSweepStep = 0.005;

/// A box of the gripper (grasp frame) placed with the grasp at T_world_grasp.
Eigen::Isometry3d box_pose(const Eigen::Isometry3d& T_world_grasp, const GripperBox& b);

/// Something that never moves: the table, or a board, wall or leg of the furniture.
struct StaticPart {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Isometry3d T_world = Eigen::Isometry3d::Identity();
  std::string name;  ///< "the table", "the shelf", ...
};

std::vector<StaticPart> static_parts(const TabletopScene& scene);
std::vector<StaticPart> static_parts(const DomesticScene& scene);

/// How the checks and the trial name an object for a person: "mug 3" (shape and instance id).
std::string object_name(const SceneObject& o);

/// FCL models of objects, in their order.
struct ObjectModels {
  std::vector<std::shared_ptr<FclMesh>> models;
  std::vector<Eigen::Isometry3d> T_world;
};
ObjectModels object_models(const std::vector<SceneObject>& objects);

/// The gripper (palm and both fingers) at one opening, and the space between its pads.
struct GripperShapes {
  explicit GripperShapes(const GripperGeometry& b);
  GripperBox boxes[3];
  fcl::Boxd shapes[3];
  GripperBox between_box;
  fcl::Boxd between;
  Eigen::Vector3d bound_centre;  ///< a sphere (grasp frame) around palm and fingers
  double bound_radius = 0;
};

/// Whether the gripper at T_world_grasp overlaps `other` at its pose; `solid`, where given, gets
/// the first of its parts that does (an index into GripperShapes::boxes, see solid_name).
bool gripper_hits(const GripperShapes& g, const Eigen::Isometry3d& T_world_grasp, const fcl::CollisionGeometryd& other,
                  const Eigen::Isometry3d& T_world_other, int* solid = nullptr);

/// "palm", "near finger" or "far finger": GripperShapes::boxes[solid].
const char* solid_name(int solid);

/// The first static part the gripper at T_world_grasp hits, or null.
const StaticPart* part_hit(const GripperShapes& g, const Eigen::Isometry3d& T_world_grasp,
                           const std::vector<StaticPart>& parts, int* solid = nullptr);

/// Whether `other` reaches into the space between the pads of the gripper at T_world_grasp.
bool between_hits(const GripperShapes& g, const Eigen::Isometry3d& T_world_grasp, const fcl::CollisionGeometryd& other,
                  const Eigen::Isometry3d& T_world_other);

}  // namespace graspd::sim::internal
