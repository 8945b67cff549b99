#pragma once
/// @file
/// The physics of one grasp trial (Simbody): the objects, the palm on its drive and the two
/// force-capped fingers, simulated through the approach, the close and the lift.

#include <limits>
#include <vector>

#include "graspd/common/config.hpp"
#include "graspd/common/gripper.hpp"
#include "internal/trial.hpp"

namespace graspd::sim::internal {

/// What the simulation of a trial came to.
struct SimOutcome {
  double final_width = 0;
  bool closed_fully = false;     ///< the fingers closed fully at the end of the close phase
  bool dropped = false;          ///< the fingers closed fully during the lift; the simulation ended there
  int lifted = -1;               ///< index into scene.objects of the lifted object, -1 none
  int lifted_count = 0;
  double best_rise = -std::numeric_limits<double>::infinity();
  double best_clearance = 0;     ///< lowest vertex above the table of the best-rising object
  double sim_time = 0;
  double sim_start = 0;          ///< s, where the simulation started on the approach
  double max_approach_force = 0; ///< N, largest force the prescribed palm motion needed while approaching
  bool jammed = false;           ///< the approach stopped: max_approach_force > approach_force_limit
  // Cost of the simulation, per phase (approach, close, lift and hold).
  int steps[3] = {0, 0, 0};      ///< integrator steps taken
  double wall_s[3] = {0, 0, 0};  ///< s, wall-clock time
  int contacts[3] = {0, 0, 0};   ///< contact pairs with a force at the end of the phase
  int mesh_faces = 0;            ///< triangles of the free objects' contact meshes
  int realizations = 0;          ///< system realizations (force evaluations) of the integrator
  bool overrun = false;          ///< the budget (TrialConfig::max_steps, max_wall_time_s) ran out
  int overrun_phase = 0;         ///< where it ran out: 0 approach, 1 close, 2 lift and hold
};

/// `approach_start` (m from the pre-grasp pose along the approach) is where the simulation starts:
/// the gripper is already moving there as it would be on the whole approach, and nothing it meets
/// before that point (the FCL sweep in run_trial says) is simulated.
SimOutcome simulate(const TrialWorld& scene, const std::vector<SceneObject>& fixed, const GripperConfig& g,
                    const GripperGeometry& boxes, const TrialConfig& cfg, double approach_start, PalmDrive& drive);

}  // namespace graspd::sim::internal
