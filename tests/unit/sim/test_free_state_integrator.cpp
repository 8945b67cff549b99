// The grasp trial's integrator (sim/src/internal/free_state_integrator.hpp): CPodes over the free
// states of a Simbody system, the prescribed ones following their Motion.

#include <cmath>

#include <gtest/gtest.h>
#include <Simbody.h>

#include "internal/free_state_integrator.hpp"

namespace graspd::sim::internal {
namespace {

using namespace SimTK;

constexpr double kMass = 0.5;        // kg, the oscillator's slider
constexpr double kStiffness = 200;   // N/m
constexpr double kDamping = 2;       // N s/m
constexpr double kStart = 0.05;      // m, released at rest from here

/// The spring and the damper on the slider (a Force::Custom as the trial's finger controller).
class SpringDamper : public Force::Custom::Implementation {
 public:
  explicit SpringDamper(const MobilizedBody::Slider& slider) : slider_(slider) {}
  void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobility_forces) const override {
    const double f = -kStiffness * slider_.getOneQ(s, 0) - kDamping * slider_.getOneU(s, 0);
    slider_.applyOneMobilityForce(s, 0, f, mobility_forces);
  }
  Real calcPotentialEnergy(const State&) const override { return 0; }

 private:
  MobilizedBody::Slider slider_;
};

/// A damped mass-spring slider, and optionally a second body on a Translation mobilizer whose
/// motion is prescribed (a sinusoid, not coupled to the slider).
struct Oscillator {
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  GeneralForceSubsystem forces{system};
  MobilizedBody::Slider slider;
  State state;

  explicit Oscillator(bool with_prescribed_body)
      : slider(matter.Ground(), Transform(), Body::Rigid(MassProperties(kMass, Vec3(0), UnitInertia(1))), Transform()) {
    Force::Custom(forces, new SpringDamper(slider));
    if (with_prescribed_body) {
      MobilizedBody::Translation moved(matter.Ground(), Transform(),
                                       Body::Rigid(MassProperties(1, Vec3(0), UnitInertia(1))), Transform());
      Motion::Sinusoid(moved, Motion::Position, 0.1, 2 * Pi, 0);
    }
    state = system.realizeTopology();
    slider.setOneQ(state, 0, kStart);
  }

  /// The analytic position at time t.
  static double exact(double t) {
    const double w0 = std::sqrt(kStiffness / kMass), zeta = kDamping / (2 * std::sqrt(kStiffness * kMass));
    const double wd = w0 * std::sqrt(1 - zeta * zeta);
    return kStart * std::exp(-zeta * w0 * t) * (std::cos(wd * t) + zeta * w0 / wd * std::sin(wd * t));
  }
};

FreeStateIntegrator::Options tight() {
  FreeStateIntegrator::Options o;
  o.accuracy = 1e-4;
  o.max_step = 0.01;
  o.max_order = 2;
  o.step_limit = 100000;
  return o;
}

TEST(FreeStateIntegrator, FollowsAnAnalyticSolution) {
  Oscillator rig(false);
  FreeStateIntegrator integrator(rig.system, rig.state, tight());
  for (const double t : {0.1, 0.37, 1.0, 2.0}) {
    ASSERT_TRUE(integrator.step_to(t));
    EXPECT_DOUBLE_EQ(integrator.time(), t);
    EXPECT_NEAR(rig.slider.getOneQ(integrator.state(), 0), Oscillator::exact(t), 5e-3 * kStart) << "t = " << t;
    EXPECT_GE(integrator.advanced_time(), t);
  }
  EXPECT_GT(integrator.steps(), 0);
  EXPECT_GT(integrator.evaluations(), integrator.steps());
}

TEST(FreeStateIntegrator, PrescribedStatesFollowTheirMotionAndCostNoEvaluations) {
  Oscillator alone(false), with(true);
  FreeStateIntegrator a(alone.system, alone.state, tight()), b(with.system, with.state, tight());
  ASSERT_TRUE(a.step_to(1.3));
  ASSERT_TRUE(b.step_to(1.3));
  // The prescribed body is exactly where its Motion says, at the reported time.
  const MobilizedBody& moved = with.matter.getMobilizedBody(MobilizedBodyIndex(2));
  EXPECT_NEAR(moved.getBodyOriginLocation(b.state())[0], 0.1 * std::sin(2 * Pi * 1.3), 1e-12);
  // CPodes integrates only the slider in both systems: the same steps and the same force
  // evaluations (its Jacobian has one column per integrated state), the same answer.
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(a.evaluations(), b.evaluations());
  EXPECT_DOUBLE_EQ(alone.slider.getOneQ(a.state(), 0), with.slider.getOneQ(b.state(), 0));
}

TEST(FreeStateIntegrator, StopsAtItsStepLimitAndGoesOn) {
  Oscillator rig(false);
  FreeStateIntegrator::Options options = tight();
  options.step_limit = 5;
  FreeStateIntegrator integrator(rig.system, rig.state, options);
  EXPECT_FALSE(integrator.step_to(1.0));
  EXPECT_LT(integrator.time(), 1.0);
  EXPECT_EQ(integrator.steps(), 5);
  int calls = 1;
  while (!integrator.step_to(1.0)) ++calls;
  EXPECT_GT(calls, 1);
  EXPECT_DOUBLE_EQ(integrator.time(), 1.0);
  EXPECT_NEAR(rig.slider.getOneQ(integrator.state(), 0), Oscillator::exact(1.0), 5e-3 * kStart);
}

}  // namespace
}  // namespace graspd::sim::internal
