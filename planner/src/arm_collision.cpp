#include "graspd/planner/arm_collision.hpp"

#include <cmath>

#include <fcl/geometry/octree/octree.h>
#include <fcl/narrowphase/collision.h>
#include <octomap/OcTree.h>

namespace graspd::planner {

struct ArmCollisionWorld::Impl {
  const kinematics::RobotGeometry& robot;
  const kinematics::AllowedCollisions& allowed;
  std::vector<std::vector<std::shared_ptr<fcl::CollisionGeometryd>>> shapes;  // per link, grown
  std::shared_ptr<octomap::OcTree> cropped;
  std::shared_ptr<fcl::OcTreed> octree;
  size_t voxels = 0;

  Impl(const kinematics::RobotGeometry& r, const kinematics::AllowedCollisions& a) : robot(r), allowed(a) {}
};

namespace {

bool inside(const ArmCollisionWorld::Box& box, const Eigen::Vector3d& p_base) {
  const Eigen::Vector3d p = box.T_base_box.inverse() * p_base;
  return (p.cwiseAbs().array() <= 0.5 * box.size.array()).all();
}

}  // namespace

ArmCollisionWorld::ArmCollisionWorld(const kinematics::RobotGeometry& robot,
                                     const kinematics::AllowedCollisions& allowed, const octomap::OcTree& map,
                                     double margin, const std::vector<Box>& ignore)
    : impl_(std::make_unique<Impl>(robot, allowed)) {
  for (size_t i = 0; i < robot.links().size(); ++i) {
    std::vector<std::shared_ptr<fcl::CollisionGeometryd>> link;
    for (const kinematics::LinkShape& s : robot.shapes(i)) link.push_back(kinematics::fcl_geometry(s, margin));
    impl_->shapes.push_back(std::move(link));
  }

  // The occupied voxels within reach, each at the map's finest resolution (a pruned leaf is split
  // back into them), set to the clamping maximum so that FCL reads them as occupied.
  const kinematics::KinematicChain& chain = robot.chain();
  const Eigen::Vector3d root = chain.root();
  const double reach = chain.reach() + margin + map.getResolution();
  const double resolution = map.getResolution();
  impl_->cropped = std::make_shared<octomap::OcTree>(resolution);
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
          if ((p - root).norm() > reach) continue;
          bool ignored = false;
          for (const Box& box : ignore) ignored = ignored || inside(box, p);
          if (ignored) continue;
          impl_->cropped->setNodeValue(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                                        static_cast<float>(p.z())),
                                       impl_->cropped->getClampingThresMaxLog());
          ++impl_->voxels;
        }
      }
    }
  }
  if (impl_->voxels > 0) impl_->octree = std::make_shared<fcl::OcTreed>(impl_->cropped);
}

ArmCollisionWorld::~ArmCollisionWorld() = default;
ArmCollisionWorld::ArmCollisionWorld(ArmCollisionWorld&&) noexcept = default;
ArmCollisionWorld& ArmCollisionWorld::operator=(ArmCollisionWorld&&) noexcept = default;

size_t ArmCollisionWorld::voxels() const { return impl_->voxels; }

std::optional<ArmCollisionWorld::Contact> ArmCollisionWorld::collision(const Eigen::VectorXd& q) const {
  const kinematics::RobotGeometry& robot = impl_->robot;
  const std::vector<Eigen::Isometry3d> poses = robot.link_poses(q);
  if (const auto self = robot.self_collision(poses, impl_->allowed)) return Contact{self->first, self->second};
  if (!impl_->octree) return std::nullopt;
  fcl::CollisionRequestd request;
  for (size_t i = 0; i < poses.size(); ++i) {
    const auto& shapes = robot.shapes(i);
    for (size_t k = 0; k < shapes.size(); ++k) {
      fcl::CollisionResultd result;
      fcl::collide(impl_->shapes[i][k].get(), poses[i] * shapes[k].T_link_shape, impl_->octree.get(),
                   Eigen::Isometry3d::Identity(), request, result);
      if (result.isCollision()) return Contact{robot.links()[i], "the map"};
    }
  }
  return std::nullopt;
}

}  // namespace graspd::planner
