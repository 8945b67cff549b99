#include "graspd/planner/grasp_checker.hpp"

#include <cmath>
#include <sstream>

#include <octomap/OcTree.h>

namespace graspd::planner {

const char* to_string(GraspCheck check) {
  switch (check) {
    case GraspCheck::Clear: return "clear";
    case GraspCheck::FromBelow: return "approach from below";
    case GraspCheck::GraspCollides: return "grasp pose collides";
    case GraspCheck::ApproachCollides: return "approach collides";
    case GraspCheck::LiftCollides: return "lift collides";
  }
  return "unknown";
}

GripperModel GripperModel::at_width(const GripperConfig& g, double width, double margin) {
  const double half_open = 0.5 * width + margin;
  const double back = g.finger_length - g.fingertip_offset;
  const double hw = 0.5 * g.finger_width + margin;
  GripperModel m;
  m.near_finger = {{-half_open - g.finger_thickness - margin, -hw, -back - margin},
                   {-half_open, hw, g.fingertip_offset + margin}};
  m.far_finger = {{half_open, -hw, -back - margin},
                  {half_open + g.finger_thickness + margin, hw, g.fingertip_offset + margin}};
  const double palm_half_x = 0.5 * g.max_opening + g.finger_thickness + margin;
  m.palm = {{-palm_half_x, -0.5 * g.palm_width - margin, -back - g.palm_depth - margin},
            {palm_half_x, 0.5 * g.palm_width + margin, -back}};
  m.between = {{-half_open, -hw, -back}, {half_open, hw, g.fingertip_offset}};
  return m;
}

GraspChecker::GraspChecker(const GripperConfig& gripper, const PlannerConfig& planner)
    : gripper_(gripper), planner_(planner) {}

namespace {

struct Voxel {
  Eigen::Vector3d centre;
  double half;
};

/// World-frame corners of a grasp-frame box.
void extend(Eigen::AlignedBox3d& bounds, const Eigen::Isometry3d& T, const Box& b) {
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? b.max.x() : b.min.x(), (i & 2) ? b.max.y() : b.min.y(),
                                 (i & 4) ? b.max.z() : b.min.z());
    bounds.extend(T * corner);
  }
}

bool collides(const std::vector<Voxel>& voxels, const Eigen::Isometry3d& T_base_gripper, const GripperModel& m) {
  const Eigen::Isometry3d T_gripper_base = T_base_gripper.inverse();
  for (const auto& v : voxels) {
    const Eigen::Vector3d q = T_gripper_base * v.centre;
    if (m.between.contains(q, v.half * std::sqrt(3.0))) continue;  // the object itself
    if (m.palm.contains(q, v.half) || m.near_finger.contains(q, v.half) || m.far_finger.contains(q, v.half)) {
      return true;
    }
  }
  return false;
}

}  // namespace

GraspCheck GraspChecker::check(const octomap::OcTree& map, const GraspProposal& grasp) const {
  const Eigen::Isometry3d& T = grasp.T_base_grasp;
  const Eigen::Vector3d approach = T.linear().col(2);
  if (std::asin(std::clamp(approach.z(), -1.0, 1.0)) > planner_.max_upward_approach_deg * M_PI / 180.0) {
    return GraspCheck::FromBelow;
  }
  const double margin = planner_.collision_margin;
  const GripperModel open = GripperModel::at_width(gripper_, grasp.width, margin);
  const GripperModel closed = GripperModel::at_width(gripper_, grasp.width, 0.0);

  // Poses along the approach (pre-grasp -> grasp) and the lift (grasp -> up).
  const auto steps = [&](double length) { return std::max(1, static_cast<int>(std::ceil(length / planner_.sweep_step))); };
  const int approach_steps = steps(gripper_.pregrasp_offset);
  const int lift_steps = steps(gripper_.lift_height);
  std::vector<Eigen::Isometry3d> approach_poses, lift_poses;
  for (int i = approach_steps; i >= 1; --i) {
    Eigen::Isometry3d P = T;
    P.translation() -= approach * (gripper_.pregrasp_offset * i / approach_steps);
    approach_poses.push_back(P);
  }
  for (int i = 1; i <= lift_steps; ++i) {
    Eigen::Isometry3d P = T;
    P.translation().z() += gripper_.lift_height * i / lift_steps;
    lift_poses.push_back(P);
  }

  // The occupied voxels anywhere near the whole motion, fetched once.
  Eigen::AlignedBox3d bounds;
  for (const auto* poses : {&approach_poses, &lift_poses}) {
    for (const auto& P : *poses) {
      extend(bounds, P, open.palm);
      extend(bounds, P, open.near_finger);
      extend(bounds, P, open.far_finger);
    }
  }
  extend(bounds, T, open.palm);
  extend(bounds, T, open.near_finger);
  extend(bounds, T, open.far_finger);
  const double pad = map.getResolution();
  const octomap::point3d lo(static_cast<float>(bounds.min().x() - pad), static_cast<float>(bounds.min().y() - pad),
                            static_cast<float>(bounds.min().z() - pad));
  const octomap::point3d hi(static_cast<float>(bounds.max().x() + pad), static_cast<float>(bounds.max().y() + pad),
                            static_cast<float>(bounds.max().z() + pad));
  std::vector<Voxel> voxels;
  for (auto it = map.begin_leafs_bbx(lo, hi), end = map.end_leafs_bbx(); it != end; ++it) {
    if (!map.isNodeOccupied(*it)) continue;
    const auto c = it.getCoordinate();
    voxels.push_back({Eigen::Vector3d(c.x(), c.y(), c.z()), 0.5 * it.getSize()});
  }

  if (collides(voxels, T, open)) return GraspCheck::GraspCollides;
  for (const auto& P : approach_poses)
    if (collides(voxels, P, open)) return GraspCheck::ApproachCollides;
  // What lies between the fingers at the grasp is what they hold: it rises with them, so it is no
  // obstacle to the lift.
  const Eigen::Isometry3d T_grasp_base = T.inverse();
  std::vector<Voxel> obstacles;
  for (const auto& v : voxels) {
    if (!closed.between.contains(T_grasp_base * v.centre, v.half * std::sqrt(3.0))) obstacles.push_back(v);
  }
  for (const auto& P : lift_poses)
    if (collides(obstacles, P, closed)) return GraspCheck::LiftCollides;
  return GraspCheck::Clear;
}

std::unique_ptr<octomap::OcTree> read_collision_map(const uint8_t* data, size_t size, double resolution) {
  if (!(resolution > 0)) return nullptr;
  std::istringstream s(std::string(reinterpret_cast<const char*>(data), size), std::ios::binary);
  auto tree = std::make_unique<octomap::OcTree>(resolution);
  if (size > 0 && !tree->readBinaryData(s)) return nullptr;
  return tree;
}

}  // namespace graspd::planner
