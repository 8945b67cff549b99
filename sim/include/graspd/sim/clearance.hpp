#pragma once
/// @file
/// Whether the open gripper can take a grasp without touching anything on its way: the grasp
/// trial's geometric checks (FCL, the one gripper model at its approach opening), made strict for
/// the data generator's labels, which have no physics to push an object aside. FCL stays inside.

#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "graspd/common/config.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::sim {

class GraspClearance {
 public:
  GraspClearance(const TabletopScene& scene, const GripperConfig& gripper);
  GraspClearance(const DomesticScene& scene, const GripperConfig& gripper);
  ~GraspClearance();
  GraspClearance(GraspClearance&&) noexcept;
  GraspClearance& operator=(GraspClearance&&) noexcept;

  struct Verdict {
    bool clear = false;
    std::string blocker;  ///< why not, for a person: "approach hits the table 35.0 mm before the grasp"
  };

  /// The grasp at T_world_grasp (x closing axis, z approach, origin the TCP) on object `target`
  /// (index into the scene's objects) is clear when the open gripper touches nothing — table,
  /// furniture, any object, the target included — at the pre-grasp pose, along the approach (5 mm
  /// steps, as the trial sweeps) and at the grasp; the target reaches between the pads and no
  /// furniture does; and the gripper lifted by gripper.lift_height touches no furniture and no
  /// object but the target. Throws std::out_of_range for a target that is not in the scene.
  Verdict check(std::size_t target, const Eigen::Isometry3d& T_world_grasp) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::sim
