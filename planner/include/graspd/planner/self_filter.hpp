#pragma once
/// @file
/// The robot's own links cut out of a frame's map, as MoveIt's self filter cuts them out of a
/// depth cloud: every occupied voxel whose centre lies inside a link's collision shape, grown by a
/// padding, at the robot's posture when the frame was taken. Without it the arm, once it is in the
/// head camera's view, is an obstacle to itself: its start posture touches "the map".
///
/// The padding covers what lies between a link's shape and the voxels its surface gives: half a
/// voxel's diagonal, the depth's noise, and a joint state a little older than the frame.

#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

#include "graspd/kinematics/robot_geometry.hpp"

namespace octomap {
class OcTree;
}

namespace graspd::planner {

class SelfFilter {
 public:
  /// The geometry must outlive the filter.
  SelfFilter(const kinematics::RobotGeometry& robot, double padding);

  /// The robot's links posed at q (the planning group's joints).
  struct Posed {
    std::vector<Eigen::Isometry3d> T_base_shape;  ///< one per shape, base frame
    std::vector<const kinematics::LinkShape*> shape;
    std::vector<double> reach;  ///< the radius about the shape's origin that holds it grown by the padding
  };
  Posed pose(const Eigen::VectorXd& q) const;

  /// Whether p (base frame) lies inside a link of the robot posed so, grown by the padding.
  bool on_robot(const Posed& robot, const Eigen::Vector3d& p) const;

  /// Makes the voxels of `map` (perception's frame map) whose centres lie on the robot at q free,
  /// and returns those centres (for the kept map: seen, and not an obstacle). `rest`, when given,
  /// receives the centres of the occupied voxels left (occupied_centres of the map after the cut).
  std::vector<Eigen::Vector3f> cut(octomap::OcTree& map, const Eigen::VectorXd& q,
                                   std::vector<Eigen::Vector3f>* rest = nullptr) const;

  double padding() const { return padding_; }

 private:
  const kinematics::RobotGeometry& robot_;
  double padding_;
};

}  // namespace graspd::planner
