#include "internal/gripper_shapes.hpp"

#include <fcl/narrowphase/collision.h>

namespace graspd::sim::internal {

Eigen::Isometry3d box_pose(const Eigen::Isometry3d& T_world_grasp, const GripperBox& b) {
  Eigen::Isometry3d T = T_world_grasp;
  T.translation() += T_world_grasp.linear() * b.centre();
  return T;
}

std::vector<StaticPart> static_parts(const TabletopScene& scene) {
  const Eigen::AlignedBox3f tb = scene.table.bounds();
  StaticPart table{std::make_shared<fcl::Boxd>(tb.sizes().cast<double>()), scene.T_world_table.cast<double>(), "the table"};
  table.geometry->computeLocalAABB();
  table.T_world.translation() += table.T_world.linear() * tb.center().cast<double>();
  return {table};
}

std::vector<StaticPart> static_parts(const DomesticScene& scene) {
  std::vector<StaticPart> parts;
  for (const auto& part : scene.furniture.parts) {
    parts.push_back({fcl_mesh(part), Eigen::Isometry3d::Identity(), "the " + scene.furniture.kind});
  }
  return parts;
}

std::string object_name(const SceneObject& o) { return o.shape + " " + std::to_string(o.id); }

ObjectModels object_models(const std::vector<SceneObject>& objects) {
  ObjectModels m;
  for (const auto& o : objects) {
    m.models.push_back(fcl_mesh(o.mesh));
    m.T_world.push_back(o.T_world_object.cast<double>());
  }
  return m;
}

GripperShapes::GripperShapes(const GripperGeometry& b)
    : boxes{b.palm, b.near_finger, b.far_finger},
      shapes{fcl::Boxd(b.palm.size()), fcl::Boxd(b.near_finger.size()), fcl::Boxd(b.far_finger.size())},
      between_box(b.between), between(b.between.size()) {
  Eigen::AlignedBox3d all;
  for (const GripperBox& box : boxes) all.extend(box.min).extend(box.max);
  bound_centre = all.center();
  bound_radius = 0.5 * all.sizes().norm();
}

bool gripper_hits(const GripperShapes& g, const Eigen::Isometry3d& T_world_grasp, const fcl::CollisionGeometryd& other,
                  const Eigen::Isometry3d& T_world_other, int* solid) {
  // Broad phase: bounding spheres, where `other` has one (computeLocalAABB was called).
  if (other.aabb_radius > 0 && (T_world_grasp * g.bound_centre - T_world_other * other.aabb_center).norm() >
                                   g.bound_radius + other.aabb_radius) {
    return false;
  }
  for (int i = 0; i < 3; ++i) {
    if (collide(g.shapes[i], box_pose(T_world_grasp, g.boxes[i]), other, T_world_other)) {
      if (solid) *solid = i;
      return true;
    }
  }
  return false;
}

const char* solid_name(int solid) {
  static const char* const kNames[] = {"palm", "near finger", "far finger"};
  return solid >= 0 && solid < 3 ? kNames[solid] : "gripper";
}

const StaticPart* part_hit(const GripperShapes& g, const Eigen::Isometry3d& T_world_grasp,
                           const std::vector<StaticPart>& parts, int* solid) {
  for (const auto& part : parts) {
    if (gripper_hits(g, T_world_grasp, *part.geometry, part.T_world, solid)) return &part;
  }
  return nullptr;
}

bool between_hits(const GripperShapes& g, const Eigen::Isometry3d& T_world_grasp, const fcl::CollisionGeometryd& other,
                  const Eigen::Isometry3d& T_world_other) {
  return collide(g.between, box_pose(T_world_grasp, g.between_box), other, T_world_other);
}

}  // namespace graspd::sim::internal
