#pragma once
/// @file
/// The one gripper model (docs/architecture.md "The gripper model"): the parallel-jaw gripper of
/// GripperConfig as boxes in its grasp frame (origin at the TCP between the finger pads, x closing,
/// z approach), and the motion that is executed with it. The analytic proposer's clearance test,
/// the planner's collision checks and the Simbody grasp trial all build their geometry here, so
/// that what is proposed, what is checked and what is simulated are the same gripper.
///
/// Execution (docs/architecture.md "Conventions", thesis §5.4): the gripper approaches *open* (approach_opening()) from the
/// pre-grasp pose along +z to the grasp pose, closes on contact (each finger sweeps from its open
/// position towards the other until it touches), and lifts vertically with what it holds.

#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "graspd/common/config.hpp"

namespace graspd {

/// An axis-aligned box in the grasp frame.
struct GripperBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();

  Eigen::Vector3d centre() const { return 0.5 * (min + max); }
  Eigen::Vector3d size() const { return max - min; }
  /// Whether p lies inside the box grown by `dilation` on every side.
  bool contains(const Eigen::Vector3d& p, double dilation = 0) const {
    return (p.array() >= min.array() - dilation).all() && (p.array() <= max.array() + dilation).all();
  }
  /// The box grown by `margin` on every side.
  GripperBox inflated(double margin) const {
    return {min - Eigen::Vector3d::Constant(margin), max + Eigen::Vector3d::Constant(margin)};
  }
};

/// The gripper's solid parts and the space between its pads at one opening, in the grasp frame.
struct GripperGeometry {
  GripperBox palm;         ///< behind the finger roots, as wide as the fully open gripper
  GripperBox near_finger;  ///< the finger on the visible contact's side (x < 0)
  GripperBox far_finger;   ///< the finger on the other side (x > 0)
  GripperBox between;      ///< between the pads over the fingers' length: what they close on
  double opening = 0;      ///< m between the pads

  /// The gripper with its pads `opening` apart, centred on the TCP.
  static GripperGeometry at_opening(const GripperConfig& gripper, double opening);
  /// The gripper as it approaches, closes from and retreats: at approach_opening(gripper).
  static GripperGeometry approaching(const GripperConfig& gripper);
  /// The palm and both fingers (the parts that must not touch anything but the object).
  std::array<GripperBox, 3> solids() const { return {palm, near_finger, far_finger}; }
  /// What the near finger sweeps while it closes from this opening onto the visible contact at
  /// x = -width / 2, grown by `margin` across the finger (y): anything in it is touched before
  /// that contact.
  GripperBox near_sweep(double width, double margin = 0) const;
  /// The rest of the space between the fingers, from the visible contact to the far pad and as
  /// wide (along y) as the palm: the object of a grasp `width` wide. It reaches the far pad because
  /// a proposed width can underestimate the side the camera does not see (whatever the far finger
  /// meets there is what it closes on), and beyond the pads' width because objects are wider than
  /// the fingers (nothing of the gripper is there: the fingers are outside it, the palm behind it).
  GripperBox held(double width) const;
};

/// The opening the gripper approaches, closes from and retreats with: gripper.pregrasp_opening
/// when set, else fully open (gripper.max_opening), as in the thesis and the grasp trial.
double approach_opening(const GripperConfig& gripper);

/// The executed motion as poses of the grasp frame in the base (world) frame.
struct GraspMotion {
  std::vector<Eigen::Isometry3d> approach;  ///< pre-grasp (first) towards the grasp, grasp excluded
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> lift;      ///< above the grasp, up to the lifted pose (last)
};

/// The grasp frame turned 180 deg about its approach (z): for a parallel jaw the same grasp, the
/// fingers on each other's contact and the wrist half a turn away.
Eigen::Isometry3d flipped_about_approach(const Eigen::Isometry3d& T_base_grasp);

/// Samples the motion of a grasp at most `step` apart: gripper.pregrasp_offset back along -z of
/// the grasp frame, the straight approach, and gripper.lift_height up along the base's +z.
GraspMotion grasp_motion(const GripperConfig& gripper, const Eigen::Isometry3d& T_base_grasp, double step);

}  // namespace graspd
