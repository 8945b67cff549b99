#include "graspd/sim/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "internal/gripper_shapes.hpp"

namespace graspd::sim {

struct GraspClearance::Impl {
  Impl(std::vector<internal::StaticPart> parts_in, const std::vector<SceneObject>& objects, const GripperConfig& g)
      : parts(std::move(parts_in)), models(internal::object_models(objects)), gripper(g),
        shapes(GripperGeometry::approaching(g)) {
    for (const auto& o : objects) names.push_back(internal::object_name(o));
  }
  std::vector<internal::StaticPart> parts;
  internal::ObjectModels models;
  std::vector<std::string> names;
  GripperConfig gripper;
  internal::GripperShapes shapes;

  /// What the gripper at T touches first ("" for nothing), the object `except` left out.
  std::string hit(const Eigen::Isometry3d& T, std::size_t except) const {
    if (const auto* part = internal::part_hit(shapes, T, parts)) return part->name;
    for (std::size_t i = 0; i < models.models.size(); ++i) {
      if (i != except && internal::gripper_hits(shapes, T, *models.models[i], models.T_world[i])) return names[i];
    }
    return {};
  }
};

GraspClearance::GraspClearance(const TabletopScene& scene, const GripperConfig& gripper)
    : impl_(std::make_unique<Impl>(internal::static_parts(scene), scene.objects, gripper)) {}
GraspClearance::GraspClearance(const DomesticScene& scene, const GripperConfig& gripper)
    : impl_(std::make_unique<Impl>(internal::static_parts(scene), scene.objects, gripper)) {}
GraspClearance::~GraspClearance() = default;
GraspClearance::GraspClearance(GraspClearance&&) noexcept = default;
GraspClearance& GraspClearance::operator=(GraspClearance&&) noexcept = default;

GraspClearance::Verdict GraspClearance::check(std::size_t target, const Eigen::Isometry3d& T_world_grasp) const {
  const Impl& m = *impl_;
  if (target >= m.models.models.size()) throw std::out_of_range("GraspClearance::check: no such object");
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  const auto blocked = [](std::string what) { return Verdict{false, std::move(what)}; };
  // From the pre-grasp pose (k = 0) to the grasp (k = steps).
  const double offset = m.gripper.pregrasp_offset;
  const int steps = std::max(1, static_cast<int>(std::ceil(offset / internal::kApproachSweepStep)));
  for (int k = 0; k <= steps; ++k) {
    Eigen::Isometry3d T = T_world_grasp;
    const double left = offset * (steps - k) / steps;
    T.translation() -= left * T_world_grasp.linear().col(2);
    const std::string what = m.hit(T, kNone);
    if (what.empty()) continue;
    if (k == 0) return blocked("pre-grasp pose collides with " + what);
    if (k == steps) return blocked("the open gripper at the grasp collides with " + what);
    char where[32];
    std::snprintf(where, sizeof where, "%.1f mm", left * 1000);
    return blocked("approach hits " + what + " " + where + " before the grasp");
  }
  for (const auto& part : m.parts) {
    if (internal::between_hits(m.shapes, T_world_grasp, *part.geometry, part.T_world)) {
      return blocked("the fingers close on " + part.name);
    }
  }
  if (!internal::between_hits(m.shapes, T_world_grasp, *m.models.models[target], m.models.T_world[target])) {
    return blocked(m.names[target] + " is not between the fingers");
  }
  Eigen::Isometry3d T_lift = T_world_grasp;
  T_lift.translation().z() += m.gripper.lift_height;
  if (const std::string what = m.hit(T_lift, target); !what.empty()) {
    return blocked("retreat pose collides with " + what);
  }
  return {true, {}};
}

}  // namespace graspd::sim
