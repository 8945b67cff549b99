#include "graspd/planner/grasp_checker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include <octomap/OcTree.h>

#include "graspd/common/sight_lines.hpp"
#include "graspd/planner/scene_map.hpp"
#include "graspd/planner/supports.hpp"

namespace graspd::planner {

const char* to_string(GraspCheck check) {
  switch (check) {
    case GraspCheck::Clear: return "clear";
    case GraspCheck::FromBelow: return "approach from below";
    case GraspCheck::GraspCollides: return "grasp pose collides";
    case GraspCheck::ApproachCollides: return "approach collides";
    case GraspCheck::CloseCollides: return "closing collides";
    case GraspCheck::LiftCollides: return "lift collides";
    case GraspCheck::ApproachUnseen: return "approach through unseen space";
    case GraspCheck::SupportCollides: return "reaches into a support";
  }
  return "unknown";
}

bool SeenSpace::seen(const Eigen::Vector3d& p_base) const {
  if (frame && frame->seen_free(p_base)) return true;
  return kept && kept->at(p_base) != Knowledge::Unknown;
}

GraspChecker::GraspChecker(const GripperConfig& gripper, const PlannerConfig& planner)
    : gripper_(gripper), planner_(planner) {}

namespace {

struct Voxel {
  Eigen::Vector3d centre;
  double half;
};

/// The checked gripper: the open gripper's solid parts grown by the collision margin, and the
/// region the object takes between its fingers, with the tolerance a voxel of its surface may lie
/// outside it (planner.object_tolerance).
struct CheckedGripper {
  std::array<GripperBox, 3> solids;
  GripperBox object;
  double object_tolerance = 0;
};

CheckedGripper checked(const GripperGeometry& g, double width, const PlannerConfig& planner) {
  CheckedGripper c{g.solids(), g.held(width), planner.object_tolerance};
  for (auto& b : c.solids) b = b.inflated(planner.collision_margin);
  return c;
}

/// Base-frame corners of a grasp-frame box.
void extend(Eigen::AlignedBox3d& bounds, const Eigen::Isometry3d& T, const GripperBox& b) {
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? b.max.x() : b.min.x(), (i & 2) ? b.max.y() : b.min.y(),
                                 (i & 4) ? b.max.z() : b.min.z());
    bounds.extend(T * corner);
  }
}

/// Whether a voxel could hold the surface of what the fingers hold: its centre within half a voxel
/// diagonal of the object's region, and in front of the visible contact, beside the pads and
/// towards the palm never nearer than planner.object_tolerance. Beyond the far pad only the half
/// diagonal: what lies farther is in the far finger's way, whatever it is.
bool in_region(const CheckedGripper& g, const Eigen::Vector3d& q, const Voxel& v) {
  const double quantum = v.half * std::sqrt(3.0);
  const double d = std::max(g.object_tolerance, quantum);
  const GripperBox& o = g.object;
  return q.x() >= o.min.x() - d && q.x() <= o.max.x() + quantum && q.y() >= o.min.y() - d && q.y() <= o.max.y() + d &&
         q.z() >= o.min.z() - d && q.z() <= o.max.z() + d;
}

bool collides(const std::vector<Voxel>& voxels, const Eigen::Isometry3d& T_base_grasp, const CheckedGripper& g) {
  const Eigen::Isometry3d T_grasp_base = T_base_grasp.inverse();
  for (const auto& v : voxels) {
    const Eigen::Vector3d q = T_grasp_base * v.centre;
    if (in_region(g, q, v)) continue;  // the object itself
    for (const auto& b : g.solids)
      if (b.contains(q, v.half)) return true;
  }
  return false;
}

/// Whether `hit` holds at any point of a grid in the box (in its own frame), the points at most
/// `spacing` apart along each edge, its faces and corners included.
template <class Hit>
bool any_grid_point(const GripperBox& box, double spacing, Hit&& hit) {
  const Eigen::Vector3d size = box.size();
  const Eigen::Array3i n = (size.array() / spacing).ceil().cast<int>().max(1);
  for (int i = 0; i <= n.x(); ++i)
    for (int j = 0; j <= n.y(); ++j)
      for (int k = 0; k <= n.z(); ++k) {
        const Eigen::Vector3d step(double(i) / n.x(), double(j) / n.y(), double(k) / n.z());
        if (hit(Eigen::Vector3d(box.min + size.cwiseProduct(step)))) return true;
      }
  return false;
}

/// Whether a solid part of the gripper at P reaches into a support's unseen body: points of each
/// part at most 1 cm apart (a box's lowest point is a corner).
bool in_support(const Supports& supports, const Eigen::Isometry3d& P, const CheckedGripper& g) {
  constexpr double kSpacing = 0.01;
  for (const auto& b : g.solids) {
    Eigen::AlignedBox3d bounds;
    extend(bounds, P, b);
    if (supports.near(bounds) && any_grid_point(b, kSpacing, [&](const Eigen::Vector3d& q) { return supports.solid(P * q); }))
      return true;
  }
  return false;
}

/// Whether the open gripper, at every pose of its approach and at the grasp (`whole_approach`; else
/// the near finger at the grasp only), lies in space that was seen. Points on a grid of the map's
/// resolution in each solid part are looked up. The far finger closes on the object's side the
/// camera does not see, so it may be in unseen space; the near finger stands in front of the
/// visible contact, so it may be unseen only within half a voxel in front of it
/// (x >= -width / 2 - resolution / 2 in the grasp frame); the palm must be seen.
bool passes_through_unseen(const SeenSpace& seen, const GraspMotion& motion, const GripperGeometry& g,
                           const GraspProposal& grasp, double resolution, bool whole_approach) {
  const double near_allowed = -0.5 * grasp.width - 0.5 * resolution;
  const Eigen::Isometry3d T_grasp_base = grasp.T_base_grasp.inverse();
  const auto unseen_in = [&](const Eigen::Isometry3d& P, const GripperBox& box, bool near_finger) {
    return any_grid_point(box, resolution, [&](const Eigen::Vector3d& local) {
      const Eigen::Vector3d p = P * local;
      if (near_finger && (T_grasp_base * p).x() >= near_allowed) return false;
      return !seen.seen(p);
    });
  };
  if (!whole_approach) return unseen_in(grasp.T_base_grasp, g.near_finger, true);
  // The approach is a straight line along the grasp's z: the palm and the near finger pass through
  // each one box, swept from the pre-grasp pose to the grasp, which is sampled once on the same
  // grid (a third of the look-ups of sampling the box at every pose of the sweep).
  double back = 0;  // z of the farthest approach pose, in the grasp frame
  bool straight = true;
  for (const auto& P : motion.approach) {
    const Eigen::Isometry3d local = T_grasp_base * P;
    const Eigen::Vector3d t = local.translation();
    straight = straight && local.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-9) && std::abs(t.x()) < 1e-9 &&
               std::abs(t.y()) < 1e-9;
    back = std::min(back, t.z());
  }
  if (straight) {
    const auto swept = [back](GripperBox b) {
      b.min.z() += back;
      return b;
    };
    return unseen_in(grasp.T_base_grasp, swept(g.palm), false) ||
           unseen_in(grasp.T_base_grasp, swept(g.near_finger), true);
  }
  std::vector<Eigen::Isometry3d> poses = motion.approach;
  poses.push_back(grasp.T_base_grasp);
  for (const auto& P : poses) {
    if (unseen_in(P, g.palm, false) || unseen_in(P, g.near_finger, true)) return true;
  }
  return false;
}

}  // namespace

GraspCheck GraspChecker::check(const octomap::OcTree& map, const GraspProposal& grasp, const SeenSpace* seen) const {
  return check(map, grasp, seen, planner_.unseen_space);
}

GraspCheck GraspChecker::check(const octomap::OcTree& map, const GraspProposal& grasp, const SeenSpace* seen,
                               const std::string& unseen_space) const {
  const Eigen::Isometry3d& T = grasp.T_base_grasp;
  const Eigen::Vector3d approach = T.linear().col(2);
  if (std::asin(std::clamp(approach.z(), -1.0, 1.0)) > planner_.max_upward_approach_deg * M_PI / 180.0) {
    return GraspCheck::FromBelow;
  }
  const GripperGeometry open_geometry = GripperGeometry::approaching(gripper_);
  const CheckedGripper open = checked(open_geometry, grasp.width, planner_);
  const GraspMotion motion = grasp_motion(gripper_, T, planner_.sweep_step);

  // The occupied voxels anywhere near the whole motion, fetched once.
  Eigen::AlignedBox3d bounds;
  for (const auto* poses : {&motion.approach, &motion.lift}) {
    for (const auto& P : *poses)
      for (const auto& b : open.solids) extend(bounds, P, b);
  }
  for (const auto& b : open.solids) extend(bounds, T, b);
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

  // The open gripper at the grasp, then from the pre-grasp pose along the approach.
  if (collides(voxels, T, open)) return GraspCheck::GraspCollides;
  for (const auto& P : motion.approach)
    if (collides(voxels, P, open)) return GraspCheck::ApproachCollides;
  if (seen && seen->supports) {
    if (in_support(*seen->supports, T, open)) return GraspCheck::SupportCollides;
    for (const auto& P : motion.approach)
      if (in_support(*seen->supports, P, open)) return GraspCheck::SupportCollides;
  }
  // The closing sweep of the near finger onto the visible contact.
  const Eigen::Isometry3d T_grasp_base = T.inverse();
  const GripperBox near_sweep = open_geometry.near_sweep(grasp.width, planner_.collision_margin);
  for (const auto& v : voxels) {
    const Eigen::Vector3d q = T_grasp_base * v.centre;
    if (near_sweep.contains(q, v.half) && !in_region(open, q, v)) return GraspCheck::CloseCollides;
  }
  // What lies between the fingers at the grasp is what they hold: it rises with them, so it is no
  // obstacle to the lift. The gripper lifts open as wide as it approached (as the trial checks the
  // retreat: the fingers' final width is not known before they close).
  std::vector<Voxel> obstacles;
  for (const auto& v : voxels) {
    if (!in_region(open, T_grasp_base * v.centre, v)) obstacles.push_back(v);
  }
  for (const auto& P : motion.lift)
    if (collides(obstacles, P, open)) return GraspCheck::LiftCollides;
  if (seen && unseen_space != "free" &&
      passes_through_unseen(*seen, motion, open_geometry, grasp, map.getResolution(),
                                   unseen_space == "avoid" || unseen_space == "prefer")) {
    return GraspCheck::ApproachUnseen;
  }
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
