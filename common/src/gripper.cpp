#include "graspd/common/gripper.hpp"

#include <algorithm>
#include <cmath>

namespace graspd {

GripperGeometry GripperGeometry::at_opening(const GripperConfig& g, double opening) {
  const double back = g.finger_length - g.fingertip_offset;  // finger roots at z = -back
  const double half = 0.5 * opening, hw = 0.5 * g.finger_width;
  GripperGeometry m;
  m.opening = opening;
  m.near_finger = {{-half - g.finger_thickness, -hw, -back}, {-half, hw, g.fingertip_offset}};
  m.far_finger = {{half, -hw, -back}, {half + g.finger_thickness, hw, g.fingertip_offset}};
  // The palm spans the fully open gripper whatever the opening: the finger guides stay in it.
  const double palm_half_x = 0.5 * g.max_opening + g.finger_thickness;
  m.palm = {{-palm_half_x, -0.5 * g.palm_width, -back - g.palm_depth}, {palm_half_x, 0.5 * g.palm_width, -back}};
  m.between = {{-half, -hw, -back}, {half, hw, g.fingertip_offset}};
  return m;
}

GripperGeometry GripperGeometry::approaching(const GripperConfig& g) { return at_opening(g, approach_opening(g)); }

GripperBox GripperGeometry::near_sweep(double width, double margin) const {
  GripperBox sweep = between;
  sweep.max.x() = std::clamp(-0.5 * width, between.min.x(), between.max.x());
  sweep.min.y() -= margin;
  sweep.max.y() += margin;
  return sweep;
}

GripperBox GripperGeometry::held(double width) const {
  GripperBox object = between;
  object.min.x() = std::clamp(-0.5 * width, between.min.x(), between.max.x());
  // Beside the pads (along y) nothing of the gripper is between the fingers either: an object
  // wider than the fingers (a tall cylinder grasped from the side) reaches there, up to the palm.
  object.min.y() = std::min(between.min.y(), palm.min.y());
  object.max.y() = std::max(between.max.y(), palm.max.y());
  return object;
}

double approach_opening(const GripperConfig& g) { return g.pregrasp_opening > 0 ? g.pregrasp_opening : g.max_opening; }

Eigen::Isometry3d flipped_about_approach(const Eigen::Isometry3d& T_base_grasp) {
  return T_base_grasp * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ());
}

GraspMotion grasp_motion(const GripperConfig& g, const Eigen::Isometry3d& T, double step) {
  // At most `step` apart; 0.07 / 0.01 is 7.000000000000001 in floating point, which is 7 steps.
  const auto steps = [&](double length) { return std::max(1, static_cast<int>(std::ceil(length / step - 1e-9))); };
  GraspMotion m;
  m.grasp = T;
  const Eigen::Vector3d approach = T.linear().col(2);
  const int n_approach = steps(g.pregrasp_offset);
  for (int i = n_approach; i >= 1; --i) {
    Eigen::Isometry3d P = T;
    P.translation() -= approach * (g.pregrasp_offset * i / n_approach);
    m.approach.push_back(P);
  }
  const int n_lift = steps(g.lift_height);
  for (int i = 1; i <= n_lift; ++i) {
    Eigen::Isometry3d P = T;
    P.translation().z() += g.lift_height * i / n_lift;
    m.lift.push_back(P);
  }
  return m;
}

}  // namespace graspd
