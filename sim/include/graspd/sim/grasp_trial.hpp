#pragma once
/// @file
/// One physics grasp trial (docs/architecture.md "Conventions", thesis §5.4): geometric pre-checks of the
/// pre-grasp and retreat poses with FCL, then a Simbody simulation of the parallel-jaw gripper
/// approaching, closing with a force limit and lifting. Simbody and FCL stay inside
/// grasp_trial.cpp; this header only needs Eigen and the scene types.

#include <string>

#include <Eigen/Geometry>

#include "graspd/common/config.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::sim {

/// The outcome of one trial: the thesis's execution failure causes (fig. 5.15) that a simulated
/// trial can produce ("no plan" and "no proposal" happen before a trial is run).
enum class TrialOutcome {
  Success,           ///< an object was lifted, touches only the gripper, fingers not fully closed
  ApproachCollides,  ///< the pre-grasp pose hits something, the approach sweep hits the table, or
                     ///< the simulated approach jams on an object (TrialConfig::approach_force_limit)
  FailedToGrasp,     ///< nothing was lifted, or the fingers closed fully (width <= min_closed_width)
  GraspedFurniture,  ///< furniture (a board's edge, a leg, the table's rim) lies between the open
                     ///< fingers at the grasp: they would close on it
  RetreatCollides,   ///< the lifted, open gripper hits the table or an object it did not grasp
  Overrun,           ///< not a grasp outcome: the simulation ran out of its budget
                     ///< (TrialConfig::max_steps, max_wall_time_s) before the trial was decided
  // An arm's (arm_executor.hpp):
  Unreachable,       ///< no arm motion to the grasp: none was planned, or it does not lead there
  ArmCollides,       ///< a link of the arm hits furniture, the table or an object on the way
};

/// "success", "approach collides", "failed to grasp", "grasped furniture", "retreat collides",
/// "trial overrun", "unreachable", "arm collides".
const char* to_string(TrialOutcome outcome);

/// Simulation parameters of a grasp trial. The gripper geometry and the execution distances
/// (pre-grasp offset, lift height, close force) come from GripperConfig.
struct TrialConfig {
  double approach_speed = 0.2;   ///< m/s, mean speed of the linear approach pre-grasp -> grasp
  double close_time = 0.5;       ///< s, the gripper stands still this long while it closes
  double lift_speed = 0.14;      ///< m/s, mean speed of the vertical (world +z) lift
  double hold_time = 0.3;        ///< s, held at the lift height before the outcome is judged
  double object_mass = 0.2;      ///< kg, used for every object that has no mass of its own
  double static_friction = 0.8;  ///< contact material, static friction coefficient
  double dynamic_friction = 0.7; ///< contact material, dynamic friction coefficient (<= static)
  double contact_stiffness = 1e6;     ///< Pa (force/area per unit strain), elastic foundation
  double contact_dissipation = 0.9;   ///< s/m, Hunt-Crossley dissipation
  double contact_thickness = 0.01;    ///< m, elastic layer thickness on every contact mesh (> 0)
  /// m between the contact points spread over each finger's box (cell centres of a grid on every
  /// side). The fingers touch objects and the table through these points and the objects'
  /// vertices (a compliant point contact of the same material), not Simbody's mesh-mesh contact,
  /// which made a trial 4-7x slower (docs/benchmarks.md). 7.5 mm and 1.5 cm cost the same within
  /// the noise with the same outcomes in BM_GraspTrialFiveObjects; 5 mm costs 1.5x.
  double finger_contact_spacing = 0.01;
  /// CPodes (BDF, Newton) relative accuracy; the absolute one is a tenth of it. 1e-2 since
  /// Newton's convergence test is CPodes' default (internal/free_state_integrator.hpp): at 5e-2
  /// with it, fingers went through a mug's wall and a bowl's rim (ShapeTrials), which the tighter
  /// test had held at 5e-2. Costs less than 5e-2 with the tighter test did (docs/benchmarks.md).
  double integrator_accuracy = 1e-2;
  double max_step = 0.005;            ///< s, largest integrator step
  /// m/s, stick-slip transition velocity of the friction model. 1e-2: with 3e-3 the held
  /// object's stick-slip made CPodes rebuild its Jacobian at almost every step of the lift
  /// (seed-1 5-object protocol: trial p99 6.0 s against 3.4 s; creep in the grip stays < 1 mm).
  double transition_velocity = 1e-2;
  /// N, the arm gives up (approach collides) when the prescribed approach needs more force than
  /// this: the gripper has jammed on an object (fingertips or palm landing on it) instead of
  /// pushing it aside. The gripper's own weight and inertia take ~7 N; jams measure 200-900 N.
  double approach_force_limit = 30;
  /// m. Only objects whose bounding box (in the grasp frame) comes this close to the box the open
  /// fingers sweep (pre-grasp to grasp) are free bodies in physics; the others within reach are
  /// welded where they stand. Every free body adds 13 states to the integrator's Newton Jacobian.
  double free_object_margin = 0.01;
  /// Budget of one trial's simulation, in integrator steps (all phases together). A trial that
  /// needs more ends as TrialOutcome::Overrun instead of running on: a stiff contact transient can
  /// otherwise take 10^4-10^5 steps of milliseconds each. A decided trial takes 0.3-3 k steps.
  int max_steps = 10000;
  /// The same budget in system realizations (force evaluations, the integrator's unit of work):
  /// a stick-slip grip can need ~20 per step while CPodes rebuilds its Newton Jacobian.
  int max_realizations = 40000;
  /// s of wall-clock time for the simulation, checked every 10 ms simulated; 0 = no limit. Off by
  /// default: unlike max_steps it makes outcomes depend on the machine and its load.
  double max_wall_time_s = 0;

  /// True when every value is usable (positive, finite, dynamic <= static friction, ...).
  bool validate() const;
};

struct TrialResult {
  TrialOutcome outcome = TrialOutcome::FailedToGrasp;
  int object_id = -1;        ///< the grasped object's id, -1 for none
  double final_width = 0;    ///< m, finger opening at the end of the simulation (0 when not simulated)
  double wall_time_s = 0;    ///< s, wall-clock time of the whole trial, pre-checks included
  int integrator_steps = 0;  ///< integrator steps the simulation took (0 when not simulated)
  /// Force evaluations (system realizations) of the simulation, 0 when not simulated: the
  /// integrator's unit of work, and a trial's cost that does not depend on the machine's speed.
  int force_evaluations = 0;
  double sim_time_s = 0;     ///< s, simulated time reached (0 when not simulated)
  /// s, simulated time at which physics started: the approach is simulated only from shortly
  /// before the open gripper first touches an object (FCL sweep); before that nothing moves.
  double sim_start_s = 0;
  std::string detail;        ///< human-readable explanation of the outcome
};

/// Runs one grasp trial on `scene` with the grasp frame `T_world_grasp` (origin at the TCP,
/// x = closing axis, z = approach direction). `width` is the proposed opening; as in the thesis
/// the gripper approaches open (approach_opening(gripper), graspd/common/gripper.hpp: the same model
/// the planner checks and the proposer tests), so `width` is only reported.
/// Sequence: pre-grasp gripper.pregrasp_offset back along -z, linear approach, close with
/// gripper.close_force until the fingers stall (at most close_time), lift gripper.lift_height along
/// world +z, hold.
/// Throws std::invalid_argument for an invalid TrialConfig or GripperConfig and
/// std::runtime_error when the simulation itself fails (integrator error).
TrialResult run_grasp_trial(const TabletopScene& scene, const Eigen::Isometry3d& T_world_grasp, double width,
                            const GripperConfig& gripper, const TrialConfig& config);

/// The same trial in a domestic scene. The furniture's parts take part in every geometric check
/// (pre-grasp, approach sweep, between the fingers, retreat); in physics each object stands on its
/// own support surface (a plane only the objects on it touch), so the gripper meets furniture in
/// the geometric checks only.
TrialResult run_grasp_trial(const DomesticScene& scene, const Eigen::Isometry3d& T_world_grasp, double width,
                            const GripperConfig& gripper, const TrialConfig& config);

}  // namespace graspd::sim
