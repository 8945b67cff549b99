// The grasp trial's finger contact (sim/src/internal/finger_contact.hpp): forces of the points on
// a finger box and of object vertices, checked against the elastic-foundation law they follow.

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <Simbody.h>

#include "graspd/sim/mesh.hpp"
#include "internal/finger_contact.hpp"
#include "internal/physics_geometry.hpp"

namespace graspd::sim::internal {
namespace {

using namespace SimTK;

constexpr double kHalf = 0.03;                        // the object: a 6 cm cube centred at its origin
const Eigen::Vector3d kFingerSize(0.01, 0.02, 0.04);  // the finger box, centred at its body origin
constexpr double kSpacing = 0.01;

/// A welded cube, a free finger and the contact between them, with the finger placed by `X_GF`.
struct Rig {
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  GeneralForceSubsystem forces{system};
  TriangleMesh cube = make_box(Eigen::Vector3f::Constant(2 * kHalf));
  MobilizedBody::Weld object;
  MobilizedBody::Free finger;
  PointContactMaterial material;
  State state;

  /// The cube turned by `angle` about `axis`.
  explicit Rig(double angle = 0, const UnitVec3& axis = UnitVec3(XAxis))
      : object(matter.Ground(), Transform(Rotation(angle, axis), Vec3(0)), Body::Rigid(MassProperties(1, Vec3(0), UnitInertia(1))), Transform()),
        finger(matter.Ground(), Transform(), Body::Rigid(MassProperties(0.05, Vec3(0), UnitInertia(1))), Transform()) {
    state = system.realizeTopology();
  }

  FingerContact contact(double plane_z = std::numeric_limits<double>::quiet_NaN()) const {
    return FingerContact({{finger, Eigen::Vector3d::Zero(), kFingerSize}}, {{object, &cube, contact_meshes(cube), material}},
                         kSpacing, material, plane_z);
  }

  /// The forces on (finger, object) with the finger at `p` moving at `v`.
  std::pair<Vec3, Vec3> forces_at(const Vec3& p, const Vec3& v, const FingerContact& c) {
    finger.setQToFitTranslation(state, p);
    finger.setUToFitLinearVelocity(state, v);
    system.realize(state, Stage::Velocity);
    Vector_<SpatialVec> body(matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
    Vector_<Vec3> particles;
    Vector mobility(state.getNU(), 0.0);
    c.calcForce(state, body, particles, mobility);
    return {body[finger.getMobilizedBodyIndex()][1], body[object.getMobilizedBodyIndex()][1]};
  }

  double pressure_per_depth() const { return material.stiffness / material.thickness; }
};

TEST(FingerContact, PadPressedIntoAFaceIsPushedOutWithTheFoundationsForce) {
  Rig rig;
  const FingerContact c = rig.contact();
  const double depth = 0.002;  // the pad (the finger's -x face) 2 mm inside the cube's +x face
  const auto [on_finger, on_object] = rig.forces_at(Vec3(kHalf + 0.5 * kFingerSize.x() - depth, 0, 0), Vec3(0), c);
  const double expected = rig.pressure_per_depth() * kFingerSize.y() * kFingerSize.z() * depth;  // 160 N
  EXPECT_NEAR(on_finger[0], expected, 1e-6 * expected);
  EXPECT_NEAR(on_finger[1], 0, 1e-9);
  EXPECT_NEAR(on_finger[2], 0, 1e-9);
  EXPECT_NEAR((on_finger + on_object).norm(), 0, 1e-9);  // equal and opposite
  rig.system.realize(rig.state, Stage::Velocity);
  EXPECT_EQ(c.count_touching_pairs(rig.state), 1);
}

TEST(FingerContact, ApproachAddsDissipationAndSlidingMeetsDynamicFriction) {
  Rig rig;
  const FingerContact c = rig.contact();
  const double depth = 0.002, f0 = rig.pressure_per_depth() * kFingerSize.y() * kFingerSize.z() * depth;
  const Vec3 p(kHalf + 0.5 * kFingerSize.x() - depth, 0, 0);
  // Pressing in at 0.1 m/s: Hunt-Crossley, f0 * (1 + 1.5 c v).
  const Vec3 pressing = rig.forces_at(p, Vec3(-0.1, 0, 0), c).first;
  EXPECT_NEAR(pressing[0], f0 * (1 + 1.5 * rig.material.dissipation * 0.1), 1e-6 * f0);
  // Sliding along +y far above the transition velocity: the dynamic coefficient, against the slip.
  const Vec3 sliding = rig.forces_at(p, Vec3(0, 0.1, 0), c).first;
  EXPECT_NEAR(sliding[0], f0, 1e-6 * f0);
  EXPECT_NEAR(sliding[1], -rig.material.dynamic_friction * f0, 1e-6 * f0);
  // At the transition velocity, the static coefficient.
  const Vec3 sticking = rig.forces_at(p, Vec3(0, rig.material.transition_velocity, 0), c).first;
  EXPECT_NEAR(sticking[1], -rig.material.static_friction * f0, 1e-6 * f0);
}

TEST(FingerContact, CornerBetweenThePadPointsStillPushes) {
  // The cube turned so that a corner points along +x: it pokes 1 mm into the pad midway between
  // the pad's points, where no pad point is inside the cube; the corner vertex carries the force.
  const UnitVec3 diagonal(Vec3(1, 1, 1));
  Rig rig(std::acos(diagonal[0]), UnitVec3(cross(Vec3(diagonal), Vec3(1, 0, 0))));
  const FingerContact c = rig.contact();
  const double corner = kHalf * std::sqrt(3.0), depth = 0.001;
  const auto [on_finger, on_object] = rig.forces_at(Vec3(corner + 0.5 * kFingerSize.x() - depth, 0, 0), Vec3(0), c);
  const double expected = rig.pressure_per_depth() * kSpacing * kSpacing * depth;  // 10 N
  EXPECT_NEAR(on_finger[0], expected, 1e-4 * expected);  // the mesh's vertices are floats
  EXPECT_NEAR(Vec3(on_finger[1], on_finger[2], 0).norm(), 0, 1e-4 * expected);
  EXPECT_NEAR((on_finger + on_object).norm(), 0, 1e-9);
}

TEST(FingerContact, TablePlaneHoldsTheFingerUpAndDistantObjectsDoNothing) {
  Rig rig;
  const double table = -0.5, depth = 0.002;
  const FingerContact c = rig.contact(table);
  const auto [on_finger, on_object] =
      rig.forces_at(Vec3(0, 0, table + 0.5 * kFingerSize.z() - depth), Vec3(0), c);
  EXPECT_NEAR(on_finger[2], rig.pressure_per_depth() * kFingerSize.x() * kFingerSize.y() * depth, 1e-6);
  EXPECT_EQ(on_object, Vec3(0));  // the cube is 0.5 m away
  EXPECT_EQ(c.count_touching_pairs(rig.state), 1);
  const auto [free_finger, free_object] = rig.forces_at(Vec3(0, 0.2, 0.3), Vec3(0), c);
  EXPECT_EQ(free_finger, Vec3(0));
  EXPECT_EQ(c.count_touching_pairs(rig.state), 0);
}

TEST(FingerContact, StribeckFrictionRisesToStaticAndSettlesAtDynamic) {
  EXPECT_DOUBLE_EQ(stribeck_friction(0.8, 0.7, 0), 0);
  EXPECT_DOUBLE_EQ(stribeck_friction(0.8, 0.7, 1), 0.8);
  EXPECT_DOUBLE_EQ(stribeck_friction(0.8, 0.7, 3), 0.7);
  EXPECT_DOUBLE_EQ(stribeck_friction(0.8, 0.7, 10), 0.7);
  EXPECT_GT(stribeck_friction(0.8, 0.7, 0.5), 0);
  EXPECT_LT(stribeck_friction(0.8, 0.7, 0.5), 0.8);
}

TEST(FingerContact, BoxSurfacePointsCoverEveryFaceOnce) {
  const SurfacePoints s = box_surface_points(Eigen::Vector3d(1, 2, 3), kFingerSize, kSpacing);
  double area = 0;
  for (double a : s.areas) area += a;
  const Eigen::Vector3d& d = kFingerSize;
  EXPECT_NEAR(area, 2 * (d.x() * d.y() + d.y() * d.z() + d.z() * d.x()), 1e-12);
  EXPECT_EQ(s.points.size(), 2u * (1 * 2 + 2 * 4 + 4 * 1));  // cells no larger than 1 cm
}

}  // namespace
}  // namespace graspd::sim::internal
