#pragma once
/// @file
/// The grasp trial's integrator: Simbody's CPodes (BDF, Newton iteration, dense LAPACK) over the
/// free states of a multibody system only. Private to graspd_sim.
///
/// Why not SimTK::CPodesIntegrator, which drives the same CPodes: it hands CPodes every q and u,
/// prescribed ones included, and tightens Newton's convergence test tenfold from CPodes' default
/// (setNonlinConvCoef(0.01), marked TODO in Simbody). In a trial 85 % of the time is CPodes'
/// finite-difference Newton Jacobian, one force evaluation per state: the palm's six prescribed
/// states were six columns of zeros in every Jacobian, and the tight test failed Newton iterations
/// that CPodes' own test accepts, and each failure rebuilt the Jacobian (docs/benchmarks.md).
/// Here CPodes sees the free q, u and z; the prescribed ones follow their Motion at every
/// evaluation, as Simbody does; the error test and its tolerances are Simbody's.

#include <memory>
#include <string>

#include <Simbody.h>

namespace graspd::sim::internal {

class FreeStateIntegrator {
 public:
  struct Options {
    double accuracy = 5e-2;  ///< CPodes' relative tolerance; the absolute one is a tenth of it (as Simbody)
    double max_step = 5e-3;  ///< s, longest internal step
    int max_order = 2;       ///< highest BDF order
    int step_limit = 500;    ///< internal steps per step_to() call at most
  };

  /// Starts at `initial` (its time, its q, u, z; prescribed states are recomputed). The system
  /// must outlive the integrator and must not change its topology meanwhile.
  FreeStateIntegrator(const SimTK::MultibodySystem& system, const SimTK::State& initial, const Options& options);
  ~FreeStateIntegrator();
  FreeStateIntegrator(const FreeStateIntegrator&) = delete;
  FreeStateIntegrator& operator=(const FreeStateIntegrator&) = delete;

  /// Integrates to time `t` (> time()), the state there interpolated from CPodes' steps. Returns
  /// false when the step limit stopped it first (state() is then at the last step). Throws
  /// std::runtime_error when CPodes fails (CPodes' message in what()).
  bool step_to(double t);

  /// The state at time(), realized to Stage::Velocity.
  const SimTK::State& state() const;
  double time() const;
  /// The furthest time at which the system has been evaluated (CPodes steps past report times).
  double advanced_time() const;
  int steps() const;
  /// Force evaluations (system realizations to Stage::Acceleration) so far.
  int evaluations() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::sim::internal
