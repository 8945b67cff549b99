#include "internal/free_state_integrator.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace graspd::sim::internal {

using SimTK::CPodes;

namespace {
// Newton's iteration has converged when its estimated error is below this share of the error
// test's tolerance: CPodes' (and CVODE's) default, which SimTK::CPodesIntegrator lowers to 0.01.
constexpr double kNewtonConvergenceCoefficient = 0.1;

std::string flag_name(CPodes& cpodes, int flag) {
  char* name = cpodes.getReturnFlagName(flag);  // malloc'ed by CPodes
  std::string out = name ? name : std::to_string(flag);
  std::free(name);
  return out;
}
}  // namespace

/// CPodes' view of the system: y = (free q, free u, z).
class FreeStateIntegrator::Impl : public SimTK::CPodesSystem {
 public:
  Impl(const SimTK::MultibodySystem& system, const SimTK::State& initial, const Options& options)
      : system_(system), matter_(system.getMatterSubsystem()), cpodes_(CPodes::ExplicitODE, CPodes::BDF, CPodes::Newton),
        work_(initial), current_(initial) {
    system_.realize(work_, SimTK::Stage::Instance);
    free_q_ = matter_.getFreeQIndex(work_);
    free_u_ = matter_.getFreeUIndex(work_);
    nz_ = work_.getNZ();
    y_.resize(static_cast<int>(free_q_.size() + free_u_.size()) + nz_);
    ydot_.resize(y_.size());
    gather_y(work_, y_);
    if (evaluate(work_.getTime(), y_, ydot_) != CPodes::Success) {
      throw std::runtime_error("FreeStateIntegrator: the initial state cannot be evaluated");
    }
    double abs_tol = 0.1 * options.accuracy;  // as SimTK::CPodesIntegrator; init() takes it as void*
    check(cpodes_.init(*this, work_.getTime(), y_, ydot_, CPodes::ScalarScalar, options.accuracy, &abs_tol), "init");
    check(cpodes_.lapackDense(y_.size()), "lapackDense");
    check(cpodes_.setErrHandlerFn(), "setErrHandlerFn");  // messages go to errorHandler() below
    check(cpodes_.setMaxOrd(options.max_order), "setMaxOrd");
    check(cpodes_.setMaxStep(options.max_step), "setMaxStep");
    check(cpodes_.setMaxNumSteps(options.step_limit), "setMaxNumSteps");
    check(cpodes_.setNonlinConvCoef(kNewtonConvergenceCoefficient), "setNonlinConvCoef");
    scatter_y(work_.getTime(), y_, current_);
  }

  bool step_to(double t) {
    double reached = current_.getTime();
    const int flag = cpodes_.step(t, &reached, y_, ydot_, CPodes::Normal);
    if (flag < 0 && flag != CPodes::TooMuchWork) {
      throw std::runtime_error("CPodes failed at t = " + std::to_string(reached) + " s (" + flag_name(cpodes_, flag) +
                               "): " + last_message_);
    }
    scatter_y(reached, y_, current_);
    return flag != CPodes::TooMuchWork;
  }

  // CPodesSystem
  int explicitODE(double t, const SimTK::Vector& y, SimTK::Vector& ydot) const override { return evaluate(t, y, ydot); }
  void errorHandler(int, const char* module, const char* function, char* message) const override {
    last_message_ = std::string(module) + "::" + function + ": " + message;
  }

  const SimTK::State& state() const { return current_; }
  double advanced_time() const {
    double t = current_.getTime();
    cpodes_.getCurrentTime(&t);
    return std::max(t, current_.getTime());
  }
  int steps() const {
    int n = 0;
    cpodes_.getNumSteps(&n);
    return n;
  }
  int evaluations() const { return evaluations_; }

 private:
  void check(int flag, const char* what) {
    if (flag < 0) throw std::runtime_error(std::string("FreeStateIntegrator: CPodes ") + what + " failed: " + last_message_);
  }

  void gather_y(const SimTK::State& s, SimTK::Vector& y) const {
    int k = 0;
    for (const SimTK::QIndex i : free_q_) y[k++] = s.getQ()[i];
    for (const SimTK::UIndex i : free_u_) y[k++] = s.getU()[i];
    for (int i = 0; i < nz_; ++i) y[k++] = s.getZ()[i];
  }

  /// `s` at time t with the free states from y and the prescribed ones from their Motions.
  void scatter_y(double t, const SimTK::Vector& y, SimTK::State& s) const {
    s.updTime() = t;
    // One upd*() each: every call invalidates the stages that depend on what it returns.
    SimTK::Vector& q = s.updQ();
    SimTK::Vector& u = s.updU();
    int k = 0;
    for (const SimTK::QIndex i : free_q_) q[i] = y[k++];
    for (const SimTK::UIndex i : free_u_) u[i] = y[k++];
    if (nz_ > 0) {
      SimTK::Vector& z = s.updZ();
      for (int i = 0; i < nz_; ++i) z[i] = y[k++];
    }
    system_.realize(s, SimTK::Stage::Time);
    system_.prescribeQ(s);
    system_.realize(s, SimTK::Stage::Position);
    system_.prescribeU(s);
    system_.realize(s, SimTK::Stage::Velocity);
  }

  int evaluate(double t, const SimTK::Vector& y, SimTK::Vector& ydot) const {
    try {
      scatter_y(t, y, work_);
      system_.realize(work_, SimTK::Stage::Acceleration);
      ++evaluations_;
      int k = 0;
      for (const SimTK::QIndex i : free_q_) ydot[k++] = work_.getQDot()[i];
      for (const SimTK::UIndex i : free_u_) ydot[k++] = work_.getUDot()[i];
      for (int i = 0; i < nz_; ++i) ydot[k++] = work_.getZDot()[i];
    } catch (const std::exception& e) {
      last_message_ = e.what();
      return CPodes::RecoverableError;  // CPodes shrinks the step and tries again
    }
    return CPodes::Success;
  }

  const SimTK::MultibodySystem& system_;
  const SimTK::SimbodyMatterSubsystem& matter_;
  mutable CPodes cpodes_;     ///< its getters are not const
  mutable SimTK::State work_;  ///< evaluated at CPodes' trial states (from the const explicitODE())
  SimTK::State current_;  ///< at the last time step_to() reached
  SimTK::Array_<SimTK::QIndex> free_q_;
  SimTK::Array_<SimTK::UIndex> free_u_;
  int nz_ = 0;
  mutable int evaluations_ = 0;
  SimTK::Vector y_, ydot_;
  mutable std::string last_message_;
};

FreeStateIntegrator::FreeStateIntegrator(const SimTK::MultibodySystem& system, const SimTK::State& initial,
                                         const Options& options)
    : impl_(std::make_unique<Impl>(system, initial, options)) {}

FreeStateIntegrator::~FreeStateIntegrator() = default;

bool FreeStateIntegrator::step_to(double t) { return impl_->step_to(t); }
const SimTK::State& FreeStateIntegrator::state() const { return impl_->state(); }
double FreeStateIntegrator::time() const { return impl_->state().getTime(); }
double FreeStateIntegrator::advanced_time() const { return impl_->advanced_time(); }
int FreeStateIntegrator::steps() const { return impl_->steps(); }
int FreeStateIntegrator::evaluations() const { return impl_->evaluations(); }

}  // namespace graspd::sim::internal
