#include "graspd/kinematics/ik.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace graspd::kinematics {

Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& T_target, const Eigen::Isometry3d& T_current) {
  Eigen::Matrix<double, 6, 1> e;
  const Eigen::AngleAxisd rotation(T_target.linear() * T_current.linear().transpose());
  e << T_target.translation() - T_current.translation(), rotation.angle() * rotation.axis();
  return e;
}

Eigen::VectorXd IkSolver::limited_step(const Eigen::Matrix<double, 6, Eigen::Dynamic>& J, const Eigen::VectorXd& q,
                                       const Eigen::Matrix<double, 6, 1>& e, double damping) const {
  // Levenberg-Marquardt on the 6-vector error, dq = J^T (J J^T + lambda I)^-1 e, with the joints
  // that the step would push past a limit stopped there and the others solving for the rest (an
  // active set): clamping the whole step instead turns it and stalls the search at the limits.
  const Eigen::Index n = q.size();
  Eigen::VectorXd stopped = Eigen::VectorXd::Zero(n);  // the moves of the joints stopped at a limit
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_free = J;
  Eigen::VectorXd dq(n);
  for (int pass = 0; pass < 3; ++pass) {
    const Eigen::Matrix<double, 6, 6> A =
        J_free * J_free.transpose() + damping * Eigen::Matrix<double, 6, 6>::Identity();
    dq = stopped + J_free.transpose() * A.ldlt().solve(e - J * stopped);
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (J_free.col(i).isZero()) continue;
      const Joint& j = chain_.joints()[static_cast<size_t>(i)];
      const double to = std::clamp(q[i] + dq[i], j.lower, j.upper);
      if (to != q[i] + dq[i]) {
        stopped[i] = to - q[i];
        J_free.col(i).setZero();
        changed = true;
      }
    }
    if (!changed) break;
  }
  return dq;
}

IkSolver::IkSolver(KinematicChain chain, IkOptions options, uint64_t seed)
    : chain_(std::move(chain)), options_(options), rng_(seed) {}

Eigen::VectorXd IkSolver::random_configuration() { return kinematics::random_configuration(chain_, rng_); }

IkResult IkSolver::solve(const Eigen::Isometry3d& T_base_target, const Eigen::VectorXd& seed) {
  using Clock = std::chrono::steady_clock;
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.time_budget_s));
  IkResult result;
  const double distance = (T_base_target.translation() - chain_.root()).norm();
  if (distance > chain_.reach()) {
    result.status = IkResult::Status::OutOfReach;
    result.q = chain_.clamped(seed);
    result.reason = fmt::format("the target is {:.3f} m from the chain's root ({}'s first joint); it reaches {:.3f} m",
                                distance, chain_.base_link(), chain_.reach());
    const Eigen::Matrix<double, 6, 1> e = pose_error(T_base_target, chain_.forward(result.q));
    result.position_error = e.head<3>().norm();
    result.orientation_error = e.tail<3>().norm();
    return result;
  }

  const auto converged = [&](const Eigen::Matrix<double, 6, 1>& e) {
    return e.head<3>().norm() <= options_.position_tolerance && e.tail<3>().norm() <= options_.orientation_tolerance;
  };
  double best = std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J, J_next;
  Eigen::VectorXd q = chain_.clamped(seed);
  do {
    ++result.attempts;
    if (result.attempts > 1) q = random_configuration();
    Eigen::Matrix<double, 6, 1> e = pose_error(T_base_target, chain_.forward(q, J));
    double cost = e.squaredNorm();
    double damping = 1e-3;
    for (int it = 0; it < options_.iterations_per_attempt; ++it) {
      if (converged(e)) break;
      const Eigen::VectorXd q_next = chain_.clamped(q + limited_step(J, q, e, damping));
      const Eigen::Matrix<double, 6, 1> e_next = pose_error(T_base_target, chain_.forward(q_next, J_next));
      const double cost_next = e_next.squaredNorm();
      if (cost_next < cost) {
        q = q_next;
        e = e_next;
        cost = cost_next;
        J.swap(J_next);
        damping = std::max(damping * 0.3, 1e-9);
      } else {
        damping *= 10;
        if (damping > 1e3) break;  // a local minimum (often at a limit): restart elsewhere
      }
      if (Clock::now() > deadline) break;
    }
    if (cost < best) {
      best = cost;
      result.q = q;
      result.position_error = e.head<3>().norm();
      result.orientation_error = e.tail<3>().norm();
    }
    if (converged(e)) {
      result.status = IkResult::Status::Solved;
      return result;
    }
  } while (Clock::now() < deadline && (options_.max_attempts <= 0 || result.attempts < options_.max_attempts));
  result.status = IkResult::Status::NoSolution;
  result.reason = fmt::format("no joint positions within the limits reach it in {:.1f} ms ({} attempts; the best is "
                              "{:.1f} mm and {:.2f} deg off)",
                              options_.time_budget_s * 1e3, result.attempts, result.position_error * 1e3,
                              result.orientation_error * 180.0 / M_PI);
  return result;
}

}  // namespace graspd::kinematics
