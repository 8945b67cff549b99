#pragma once
/// @file
/// What the free gripper's trial (grasp_trial.cpp) and the arm's (arm_executor.cpp) share: the
/// scene as a trial sees it, what carries the palm through the simulation, and the trial itself.
/// Private to graspd_sim.

#include <vector>

#include <Eigen/Geometry>
#include <Simbody.h>

#include "graspd/common/config.hpp"
#include "graspd/sim/grasp_trial.hpp"
#include "graspd/sim/tabletop.hpp"
#include "internal/gripper_shapes.hpp"

namespace graspd::sim::internal {

/// The scene as a trial sees it: objects standing on horizontal supports, and static parts
/// (the table, or the furniture's boards, walls and legs) for the geometric checks.
struct TrialWorld {
  std::vector<SceneObject> objects;
  std::vector<int> support_of;    ///< per object, index into support_z
  std::vector<double> support_z;  ///< heights of the support surfaces
  std::vector<StaticPart> parts;
  /// Tabletop: the table top is a half-space every body touches, the gripper included. Otherwise
  /// each support is a half-space only its own objects touch; the gripper meets furniture in the
  /// geometric checks (a shelf board above an object is not a half-space anyone may be under).
  bool table_plane = false;
};

TrialWorld world_of(const TabletopScene& scene);
TrialWorld world_of(const DomesticScene& scene);

/// What carries the palm through the simulation: from the pre-grasp pose (at time 0) along the
/// approach to the grasp, still there while the fingers close, then up by the lift. The free
/// gripper's is a prescribed translation of the grasp frame; an arm's is its joints following
/// their trajectories, the palm welded to its wrist.
class PalmDrive {
 public:
  virtual ~PalmDrive() = default;
  /// s at which the TCP has come `travelled` m of the way from the pre-grasp pose to the grasp.
  virtual double approach_time(double travelled) const = 0;
  /// s at which the palm arrives at the grasp; the fingers start closing then.
  virtual double approach_duration() const = 0;
  /// s the lift takes.
  virtual double lift_duration() const = 0;
  /// The lift starts at time t: first the planned time, later possibly earlier (the fingers have
  /// stalled), never before a time the integrator has already evaluated.
  virtual void set_lift_start(double t) = 0;
  /// Adds the bodies from Ground to the palm and returns the palm's (its body frame the grasp
  /// frame at the TCP).
  virtual SimTK::MobilizedBody mount(SimTK::SimbodyMatterSubsystem& matter, const SimTK::Body::Rigid& palm) = 0;
  /// N, the force the drive exerts on the palm at `s` (realized to Stage::Acceleration): the
  /// gripper's weight and inertia, and whatever it pushes against.
  virtual double push_force(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s) const = 0;
};

/// The trial of grasp_trial.hpp on `world`, the palm carried by `drive`; null: the free gripper
/// on its prescribed line at the configured speeds (run_grasp_trial).
TrialResult run_trial(const TrialWorld& world, const Eigen::Isometry3d& T_world_grasp, double width,
                      const GripperConfig& gripper, const TrialConfig& config, PalmDrive* drive);

}  // namespace graspd::sim::internal
