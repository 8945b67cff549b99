#include "graspd/planner/self_filter.hpp"

#include <cmath>

#include <octomap/OcTree.h>

#include "graspd/planner/scene_map.hpp"

namespace graspd::planner {

SelfFilter::SelfFilter(const kinematics::RobotGeometry& robot, double padding) : robot_(robot), padding_(padding) {}

SelfFilter::Posed SelfFilter::pose(const Eigen::VectorXd& q) const {
  Posed out;
  const std::vector<Eigen::Isometry3d> links = robot_.link_poses(q);
  for (size_t i = 0; i < links.size(); ++i) {
    for (const kinematics::LinkShape& s : robot_.shapes(i)) {
      out.T_base_shape.push_back(links[i] * s.T_link_shape);
      out.shape.push_back(&s);
      out.reach.push_back(kinematics::bounding_radius(s, padding_));
    }
  }
  return out;
}

bool SelfFilter::on_robot(const Posed& robot, const Eigen::Vector3d& p) const {
  const double pad = padding_;
  for (size_t i = 0; i < robot.shape.size(); ++i) {
    const Eigen::Isometry3d& T = robot.T_base_shape[i];
    if ((p - T.translation()).squaredNorm() > robot.reach[i] * robot.reach[i]) continue;
    const Eigen::Vector3d local = T.inverse() * p;
    const kinematics::LinkShape& s = *robot.shape[i];
    switch (s.kind) {
      case kinematics::LinkShape::Kind::Box:
        if ((local.cwiseAbs() - 0.5 * s.size).maxCoeff() <= pad) return true;
        break;
      case kinematics::LinkShape::Kind::Cylinder:
        if (std::hypot(local.x(), local.y()) <= s.size.x() + pad && std::abs(local.z()) <= 0.5 * s.size.y() + pad) {
          return true;
        }
        break;
      case kinematics::LinkShape::Kind::Sphere:
        if (local.norm() <= s.size.x() + pad) return true;
        break;
    }
  }
  return false;
}

std::vector<Eigen::Vector3f> SelfFilter::cut(octomap::OcTree& map, const Eigen::VectorXd& q,
                                             std::vector<Eigen::Vector3f>* rest) const {
  const Posed robot = pose(q);
  std::vector<Eigen::Vector3f> on;
  if (rest) rest->clear();
  for (const Eigen::Vector3f& c : occupied_centres(map)) {
    if (on_robot(robot, c.cast<double>())) {
      on.push_back(c);
    } else if (rest) {
      rest->push_back(c);
    }
  }
  // Set free rather than deleted: OctoMap 1.9.7's deleteNode fails an assertion on a pruned leaf,
  // while setNodeValue splits one down to the voxel. Every check reads only occupied voxels.
  const float free = map.getClampingThresMinLog();
  for (const Eigen::Vector3f& c : on) map.setNodeValue(octomap::point3d(c.x(), c.y(), c.z()), free, true);
  if (!on.empty()) map.updateInnerOccupancy();
  return on;
}

}  // namespace graspd::planner
