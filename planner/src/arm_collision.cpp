#include "graspd/planner/arm_collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <nanoflann.hpp>
#include <octomap/OcTree.h>

#include "graspd/planner/scene_map.hpp"

namespace graspd::planner {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// Nearest voxels looked at for one sphere when some voxels are ignored: past them, the clearance
/// is bounded by the farthest of them.
constexpr size_t kIgnoredNeighbours = 16;
/// m. Two links whose spheres come closer than this are measured exactly (FCL's GJK distance) for a
/// motion's step: the spheres of a big box (the torso) bulge centimetres beyond it, and the tucked
/// arm rests centimetres from the torso.
constexpr double kMeasureBelow = 0.05;
/// m taken off a measured distance: GJK's answer is approximate.
constexpr double kDistanceSlack = 0.001;

/// The voxel centres as nanoflann reads a point cloud.
struct VoxelCloud {
  std::vector<Eigen::Vector3d> centres;
  size_t kdtree_get_point_count() const { return centres.size(); }
  double kdtree_get_pt(size_t i, size_t axis) const { return centres[i][static_cast<Eigen::Index>(axis)]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const {
    return false;
  }
};
using VoxelTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, VoxelCloud>, VoxelCloud, 3>;

/// Obstacle voxels of one kind and their k-d tree.
struct Voxels {
  VoxelCloud cloud;
  std::unique_ptr<VoxelTree> tree;  ///< none when there are no voxels
  void index() {
    if (!cloud.centres.empty()) tree = std::make_unique<VoxelTree>(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  }
};

struct Link {
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> shapes;  ///< grown by the margin
  std::vector<kinematics::Sphere> spheres;                       ///< hold them
  std::vector<double> speed;  ///< per group joint: kinematics::RobotGeometry::speed_bound
  /// Moved by a revolute joint: an arm link, which keeps to seen space. The robot's body (moved
  /// by the torso lift at most) rises and sinks in its own column, which its camera cannot see.
  bool keeps_to_seen = false;
};

bool ignored(const std::vector<ArmCollisionWorld::Box>& ignore, const Eigen::Vector3d& p) {
  return std::any_of(ignore.begin(), ignore.end(), [&](const ArmCollisionWorld::Box& b) { return b.contains(p); });
}

}  // namespace

bool ArmCollisionWorld::Box::contains(const Eigen::Vector3d& p_base) const {
  const Eigen::Vector3d p = T_base_box.inverse() * p_base;
  return (p.cwiseAbs().array() <= 0.5 * size.array()).all();
}

struct ArmCollisionWorld::Impl {
  const kinematics::RobotGeometry& robot;
  const kinematics::AllowedCollisions& allowed;
  double margin = 0, resolution = 0;
  std::vector<Link> links;
  std::vector<std::pair<size_t, size_t>> checked;  ///< self-collision pairs, a < b
  /// Per checked pair and group joint: how fast the joint moves one link of the pair against the
  /// other (a joint that moves both moves them together: 0).
  std::vector<std::vector<double>> relative_speed;
  Voxels occupied;  ///< within reach
  Voxels unseen;    ///< the border of unseen space within reach (Unseen), away from the robot
  std::shared_ptr<fcl::Boxd> voxel;
  double voxel_half_diagonal = 0;

  Impl(const kinematics::RobotGeometry& r, const kinematics::AllowedCollisions& a) : robot(r), allowed(a) {}

  /// One configuration's check. With clearances, link_clear[i] is a lower bound on link i's distance
  /// to every voxel that is not ignored and pair_clear[k] on checked pair k's distance (both <= 0
  /// where the spheres touch but the shapes do not).
  struct Probe {
    std::vector<double> link_clear, pair_clear;
  };
  std::optional<Contact> check(const Eigen::VectorXd& q, const Skip& skip, Probe* probe) const;

  /// A lower bound on the distance from a sphere's surface to the nearest voxel not ignored.
  double clearance(const Voxels& voxels, const Eigen::Vector3d& centre, double radius,
                   const std::vector<Box>& ignore) const;
  /// Whether the link touches one of the voxels; `clear`: its spheres' clearances from them.
  bool touches(const Voxels& voxels, size_t link, const Eigen::Isometry3d& T_base_link,
               const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& clear,
               const std::vector<Box>& ignore) const;
};

double ArmCollisionWorld::Impl::clearance(const Voxels& voxels, const Eigen::Vector3d& c, double radius,
                                          const std::vector<Box>& ignore) const {
  const VoxelCloud& cloud = voxels.cloud;
  const std::unique_ptr<VoxelTree>& tree = voxels.tree;
  if (!tree) return kInfinity;
  const size_t k = ignore.empty() ? 1 : std::min(kIgnoredNeighbours, cloud.centres.size());
  uint32_t index[kIgnoredNeighbours];
  double squared[kIgnoredNeighbours];
  const size_t found = tree->knnSearch(c.data(), k, index, squared);
  for (size_t i = 0; i < found; ++i) {
    if (!ignored(ignore, cloud.centres[index[i]])) return std::sqrt(squared[i]) - radius - voxel_half_diagonal;
  }
  // Every voxel looked at is ignored: none that is not is nearer than the farthest of them.
  if (found == cloud.centres.size()) return kInfinity;
  return std::sqrt(squared[found - 1]) - radius - voxel_half_diagonal;
}

bool ArmCollisionWorld::Impl::touches(const Voxels& voxels, size_t i, const Eigen::Isometry3d& T_base_link,
                                      const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& clear,
                                      const std::vector<Box>& ignore) const {
  const VoxelCloud& cloud = voxels.cloud;
  const VoxelTree& tree = *voxels.tree;
  // The voxels near the spheres that touch one; each against every shape of the link.
  std::vector<uint32_t> near;
  std::vector<std::pair<uint32_t, double>> hits;
  const nanoflann::SearchParams unsorted(32, 0, false);
  for (size_t s = 0; s < centres.size(); ++s) {
    if (clear[s] > 0) continue;
    const double r = links[i].spheres[s].radius + voxel_half_diagonal;
    tree.radiusSearch(centres[s].data(), r * r, hits, unsorted);
    for (const auto& [index, squared] : hits) near.push_back(index);
  }
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  const auto& shapes = robot.shapes(i);
  fcl::CollisionRequestd request;
  for (uint32_t v : near) {
    const Eigen::Vector3d& p = cloud.centres[v];
    if (ignored(ignore, p)) continue;
    const Eigen::Isometry3d T_voxel{Eigen::Translation3d(p)};
    for (size_t k = 0; k < shapes.size(); ++k) {
      fcl::CollisionResultd result;
      fcl::collide(links[i].shapes[k].get(), T_base_link * shapes[k].T_link_shape, voxel.get(), T_voxel, request,
                   result);
      if (result.isCollision()) return true;
    }
  }
  return false;
}

std::optional<ArmCollisionWorld::Contact> ArmCollisionWorld::Impl::check(const Eigen::VectorXd& q, const Skip& skip,
                                                                        Probe* probe) const {
  const std::vector<Box>& ignore = skip.ignore;
  const std::vector<Eigen::Isometry3d> poses = robot.link_poses(q);
  const auto& names = robot.links();
  std::vector<std::vector<Eigen::Vector3d>> centres(links.size());
  for (size_t i = 0; i < links.size(); ++i) {
    for (const auto& s : links[i].spheres) centres[i].push_back(poses[i] * s.centre);
  }
  if (probe) {
    probe->link_clear.assign(links.size(), kInfinity);
    probe->pair_clear.assign(checked.size(), kInfinity);
  }

  // Self-collision first, pairs in the order RobotGeometry::self_collision takes them.
  for (size_t k = 0; k < checked.size(); ++k) {
    const auto [a, b] = checked[k];
    double clear = kInfinity;
    for (size_t i = 0; i < centres[a].size(); ++i) {
      for (size_t j = 0; j < centres[b].size(); ++j) {
        clear = std::min(clear, (centres[a][i] - centres[b][j]).norm() - links[a].spheres[i].radius -
                                    links[b].spheres[j].radius);
      }
    }
    clear += 2 * margin;  // the spheres hold the shapes grown by the margin; self-collision is ungrown
    if (clear <= 0 && robot.links_collide(a, b, poses)) {
      return names[a] < names[b] ? Contact{names[a], names[b]} : Contact{names[b], names[a]};
    }
    if (probe && clear < kMeasureBelow) clear = std::max(clear, robot.links_distance(a, b, poses) - kDistanceSlack);
    if (probe) probe->pair_clear[k] = clear;
  }

  for (size_t i = 0; i < links.size(); ++i) {
    if (skip.tool_checked && robot.on_tool(i)) continue;  // clearance infinite: the gripper check's
    const std::pair<const Voxels*, const char*> kinds[] = {{&occupied, "the map"}, {&unseen, "unseen space"}};
    for (const auto& [voxels, what] : kinds) {
      if (voxels == &unseen && !links[i].keeps_to_seen) continue;
      std::vector<double> clear(centres[i].size());
      bool touching = false;
      for (size_t s = 0; s < centres[i].size(); ++s) {
        clear[s] = clearance(*voxels, centres[i][s], links[i].spheres[s].radius, ignore);
        touching = touching || clear[s] <= 0;
        if (probe) probe->link_clear[i] = std::min(probe->link_clear[i], clear[s]);
      }
      if (touching && touches(*voxels, i, poses[i], centres[i], clear, ignore)) return Contact{names[i], what};
    }
  }
  return std::nullopt;
}

ArmCollisionWorld::ArmCollisionWorld(const kinematics::RobotGeometry& robot,
                                     const kinematics::AllowedCollisions& allowed, const octomap::OcTree& map,
                                     double margin, double motion_resolution)
    : ArmCollisionWorld(robot, allowed, map, margin, motion_resolution, Unseen{}) {}

ArmCollisionWorld::ArmCollisionWorld(const kinematics::RobotGeometry& robot,
                                     const kinematics::AllowedCollisions& allowed, const octomap::OcTree& map,
                                     double margin, double motion_resolution, const Unseen& unseen)
    : impl_(std::make_unique<Impl>(robot, allowed)) {
  impl_->margin = margin;
  impl_->resolution = motion_resolution;
  const auto& names = robot.links();
  const int dof = robot.chain().dof();
  for (size_t i = 0; i < names.size(); ++i) {
    Link link;
    for (const kinematics::LinkShape& s : robot.shapes(i)) {
      link.shapes.push_back(kinematics::fcl_geometry(s, margin));
      for (const auto& sphere : kinematics::covering_spheres(s, margin)) link.spheres.push_back(sphere);
    }
    for (int j = 0; j < dof; ++j) {
      link.speed.push_back(robot.speed_bound(i, j, margin));
      const bool revolute = robot.chain().joints()[static_cast<size_t>(j)].type != kinematics::Joint::Type::Prismatic;
      link.keeps_to_seen = link.keeps_to_seen || (revolute && link.speed.back() > 0);
    }
    impl_->links.push_back(std::move(link));
  }
  for (size_t a = 0; a < names.size(); ++a) {
    for (size_t b = a + 1; b < names.size(); ++b) {
      if (allowed.allowed(names[a], names[b])) continue;
      impl_->checked.emplace_back(a, b);
      std::vector<double> relative(static_cast<size_t>(dof), 0);
      for (size_t j = 0; j < relative.size(); ++j) {
        const double sa = impl_->links[a].speed[j], sb = impl_->links[b].speed[j];
        if ((sa > 0) != (sb > 0)) relative[j] = std::max(sa, sb);
      }
      impl_->relative_speed.push_back(std::move(relative));
    }
  }

  // The occupied voxels within reach, each at the map's finest resolution (a pruned leaf is split
  // back into them).
  const kinematics::KinematicChain& chain = robot.chain();
  const Eigen::Vector3d root = chain.root();
  const double resolution = map.getResolution();
  double extent = 0;  // of the tip's shapes past the flange: the reach is the TCP's
  for (const auto& link : impl_->links) {
    for (const auto& s : link.spheres) extent = std::max(extent, s.centre.norm() + s.radius);
  }
  const double reach = chain.reach() + extent + resolution;
  for (auto it = map.begin_leafs(), end = map.end_leafs(); it != end; ++it) {
    if (!map.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const int n = std::max(1, static_cast<int>(std::lround(size / resolution)));
    const Eigen::Vector3d corner =
        Eigen::Vector3d(it.getX(), it.getY(), it.getZ()) - Eigen::Vector3d::Constant(0.5 * size - 0.5 * resolution);
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        for (int c = 0; c < n; ++c) {
          const Eigen::Vector3d p = corner + resolution * Eigen::Vector3d(a, b, c);
          if ((p - root).norm() <= reach) impl_->occupied.cloud.centres.push_back(p);
        }
      }
    }
  }
  if (unseen.kept) {
    // The robot's own links at the start, padded: the spheres that hold them.
    std::vector<std::pair<Eigen::Vector3d, double>> own;
    const std::vector<Eigen::Isometry3d> poses = robot.link_poses(unseen.posture);
    for (size_t i = 0; i < impl_->links.size(); ++i) {
      for (const auto& s : impl_->links[i].spheres) own.emplace_back(poses[i] * s.centre, s.radius + unseen.self_padding);
    }
    const auto shoulder = std::find_if(impl_->links.begin(), impl_->links.end(), [](const Link& l) { return l.keeps_to_seen; });
    if (shoulder != impl_->links.end()) {
      own.emplace_back(poses[static_cast<size_t>(shoulder - impl_->links.begin())].translation(), unseen.shoulder_space);
    }
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(reach);
    for (const Eigen::Vector3d& p : unseen.kept->unseen_border(root - half, root + half)) {
      if ((p - root).norm() > reach) continue;
      const bool robot_itself = std::any_of(own.begin(), own.end(), [&](const auto& s) {
        return (p - s.first).squaredNorm() <= s.second * s.second;
      });
      if (!robot_itself) impl_->unseen.cloud.centres.push_back(p);
    }
  }
  impl_->voxel = std::make_shared<fcl::Boxd>(resolution, resolution, resolution);
  impl_->voxel_half_diagonal = 0.5 * std::sqrt(3.0) * resolution;
  impl_->occupied.index();
  impl_->unseen.index();
}

ArmCollisionWorld::~ArmCollisionWorld() = default;
ArmCollisionWorld::ArmCollisionWorld(ArmCollisionWorld&&) noexcept = default;
ArmCollisionWorld& ArmCollisionWorld::operator=(ArmCollisionWorld&&) noexcept = default;

size_t ArmCollisionWorld::voxels() const { return impl_->occupied.cloud.centres.size(); }
size_t ArmCollisionWorld::unseen_voxels() const { return impl_->unseen.cloud.centres.size(); }
double ArmCollisionWorld::margin() const { return impl_->margin; }
double ArmCollisionWorld::voxel_size() const { return impl_->voxel->side.x(); }
double ArmCollisionWorld::motion_resolution() const { return impl_->resolution; }
const kinematics::KinematicChain& ArmCollisionWorld::chain() const { return impl_->robot.chain(); }
const kinematics::RobotGeometry& ArmCollisionWorld::robot() const { return impl_->robot; }

std::optional<ArmCollisionWorld::Contact> ArmCollisionWorld::collision(const Eigen::VectorXd& q, const Skip& skip) const {
  return impl_->check(q, skip, nullptr);
}

std::optional<ArmCollisionWorld::MotionContact> ArmCollisionWorld::motion_collision(const Eigen::VectorXd& a,
                                                                                   const Eigen::VectorXd& b,
                                                                                   const Skip& skip,
                                                                                   int* checks) const {
  const Impl& w = *impl_;
  const Eigen::VectorXd dq = b - a;
  // How far any point of each link moves over the whole motion, at most.
  std::vector<double> travel(w.links.size(), 0);
  for (size_t i = 0; i < w.links.size(); ++i) {
    for (Eigen::Index j = 0; j < dq.size(); ++j) travel[i] += w.links[i].speed[static_cast<size_t>(j)] * std::abs(dq[j]);
  }
  std::vector<double> pair_travel(w.checked.size(), 0);  // of one link of a pair against the other
  for (size_t k = 0; k < w.checked.size(); ++k) {
    for (Eigen::Index j = 0; j < dq.size(); ++j) pair_travel[k] += w.relative_speed[k][static_cast<size_t>(j)] * std::abs(dq[j]);
  }
  Impl::Probe probe;
  double t = 0;
  for (int n = 1;; ++n) {
    if (checks) *checks = n;
    if (auto contact = w.check(a + t * dq, skip, &probe)) return MotionContact{*contact, t};
    if (t >= 1) return std::nullopt;
    // The longest step on which nothing can reach what it is clear of (a link touching only by
    // its spheres steps by the resolution).
    double step = 1 - t;
    for (size_t i = 0; i < w.links.size(); ++i) {
      if (travel[i] > 0) step = std::min(step, std::max(probe.link_clear[i], w.resolution) / travel[i]);
    }
    for (size_t k = 0; k < w.checked.size(); ++k) {
      if (pair_travel[k] > 0) step = std::min(step, std::max(probe.pair_clear[k], w.resolution) / pair_travel[k]);
    }
    t = std::min(1.0, t + step);
  }
}

}  // namespace graspd::planner
