#pragma once
/// @file
/// Inverse kinematics with joint limits: damped least squares (Levenberg-Marquardt) from a seed,
/// restarted from random configurations within a time budget, as TRAC-IK restarts KDL. A pose it
/// does not reach within the tolerance is reported unreachable, never approximated.

#include <cstdint>
#include <random>
#include <string>

#include "graspd/kinematics/chain.hpp"

namespace graspd::kinematics {

struct IkOptions {
  double position_tolerance = 1e-5;     ///< m (TRAC-IK's benchmark: 1e-5)
  double orientation_tolerance = 1e-5;  ///< rad, the angle between the TCP's and the target's frames
  double time_budget_s = 0.005;         ///< wall time for one solve, restarts included (TRAC-IK: 5 ms)
  int iterations_per_attempt = 15;     ///< damped steps before a restart from a random configuration
  /// Attempts at most, the seed's included (0: as many as the budget allows). 1: no restarts, a
  /// solution near the seed or none (following a line, a restart would jump to another posture).
  int max_attempts = 0;
};

struct IkResult {
  enum class Status {
    Solved,        ///< q reaches the target within the tolerances and the joint limits
    OutOfReach,    ///< the target is farther from the chain's root than the chain can stretch
    NoSolution,    ///< no attempt within the time budget reached the tolerances
  };
  Status status = Status::NoSolution;
  Eigen::VectorXd q;             ///< Solved: the joint positions; otherwise the best found
  double position_error = 0;     ///< m, of q
  double orientation_error = 0;  ///< rad, of q
  int attempts = 0;              ///< the seed's attempt and the restarts
  std::string reason;            ///< why not, for a person
  bool solved() const { return status == Status::Solved; }
};

/// The IK solver of one chain; not thread-safe (its restarts draw from its own generator), one per
/// thread.
class IkSolver {
 public:
  explicit IkSolver(KinematicChain chain, IkOptions options = {}, uint64_t seed = 1);

  /// Joint positions that put the TCP at T_base_target, starting from seed (dof() values, clamped
  /// into the limits).
  IkResult solve(const Eigen::Isometry3d& T_base_target, const Eigen::VectorXd& seed);

  /// A configuration drawn uniformly within the joint limits (continuous joints: -pi..pi).
  Eigen::VectorXd random_configuration();

  const KinematicChain& chain() const { return chain_; }
  const IkOptions& options() const { return options_; }

 private:
  Eigen::VectorXd limited_step(const Eigen::Matrix<double, 6, Eigen::Dynamic>& J, const Eigen::VectorXd& q,
                               const Eigen::Matrix<double, 6, 1>& e, double damping) const;

  KinematicChain chain_;
  IkOptions options_;
  std::mt19937_64 rng_;
};

/// The translation and rotation-vector error of T_current against T_target, in the base frame
/// (linear first): what the solver drives to zero.
Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& T_target, const Eigen::Isometry3d& T_current);

}  // namespace graspd::kinematics
