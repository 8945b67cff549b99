#include "graspd/sim/grasp_trial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include <Simbody.h>

#include "graspd/common/gripper.hpp"
#include "internal/finger_contact.hpp"
#include "internal/free_state_integrator.hpp"
#include "internal/gripper_shapes.hpp"
#include "internal/physics_geometry.hpp"
#include "internal/trial.hpp"

namespace graspd::sim {

const char* to_string(TrialOutcome outcome) {
  switch (outcome) {
    case TrialOutcome::Success: return "success";
    case TrialOutcome::ApproachCollides: return "approach collides";
    case TrialOutcome::FailedToGrasp: return "failed to grasp";
    case TrialOutcome::GraspedFurniture: return "grasped furniture";
    case TrialOutcome::RetreatCollides: return "retreat collides";
    case TrialOutcome::Overrun: return "trial overrun";
    case TrialOutcome::Unreachable: return "unreachable";
    case TrialOutcome::ArmCollides: return "arm collides";
  }
  return "unknown";
}

bool TrialConfig::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  return positive(approach_speed) && positive(close_time) && positive(lift_speed) && std::isfinite(hold_time) &&
         hold_time >= 0 && positive(object_mass) && std::isfinite(static_friction) && std::isfinite(dynamic_friction) &&
         dynamic_friction >= 0 && static_friction >= dynamic_friction && positive(contact_stiffness) &&
         std::isfinite(contact_dissipation) && contact_dissipation >= 0 && positive(contact_thickness) &&
         positive(integrator_accuracy) && integrator_accuracy < 1 && positive(max_step) &&
         positive(transition_velocity) && positive(approach_force_limit) && max_steps > 0 && max_realizations > 0 &&
         std::isfinite(max_wall_time_s) && max_wall_time_s >= 0 && std::isfinite(free_object_margin) &&
         free_object_margin >= 0 && positive(finger_contact_spacing);
}

namespace {

using internal::collide;
using internal::contact_mesh;
using internal::to_simtk;
using internal::to_simtk_rotation;
using internal::TrialWorld;

// Physical constants of the simulated gripper that are not geometry (GripperConfig holds that).
constexpr double kFingerMass = 0.05;  // kg per finger
constexpr double kPalmMass = 0.5;     // kg (its motion is prescribed; the mass only loads the fingers' sliders)
// Finger controller. Before closing: PD on the open position. While closing: a speed controller
// whose demand at rest (gain x closing speed) is the force cap, so a blocked finger presses with
// exactly the cap and a finger that closes freely is held at the closing speed. A higher gain (it
// was 4 x cap / speed) only made the force saturate and unsaturate at every touch, and the
// integrator rebuild its Jacobian each time (docs/benchmarks.md).
constexpr double kOpenStiffness = 2000;  // N/m
constexpr double kOpenDamping = 20;      // N s/m (about critical for kFingerMass)
constexpr double kCloseFraction = 0.75;  // unobstructed fingers close fully after this share of close_time
constexpr double kSpeedGainTimesCap = 1; // speed-controller gain = cap / closing speed
// End stops of the finger sliders (fully open, fully closed).
constexpr double kStopStiffness = 1e5;  // N/m
constexpr double kStopDissipation = 1;  // s/m
// Outcome thresholds.
constexpr double kTableClearance = 1e-3;  // m, a lifted object's lowest vertex must be this far above the table
constexpr double kApproachReport = 0.01;  // s, interval at which the approach force is sampled
// The trial checks its budget (TrialConfig::max_steps, max_wall_time_s) after every this much
// simulated time (report times interpolate; they do not restart the integrator).
constexpr double kBudgetCheckInterval = 0.01;  // s
// Per step_to() call, the integrator's step limit is this share of max_steps, so that a budget is
// not overshot by more within one check interval.
constexpr int kStepLimitShare = 10;
// The close phase ends early once both fingers have moved slower than kStallSpeed (relative to
// the palm) at kStallChecks budget checks in a row, and at least kMinCloseTime after closing began.
constexpr double kStallSpeed = 2e-3;   // m/s
constexpr int kStallChecks = 5;        // 50 ms
constexpr double kMinCloseTime = 0.1;  // s
// The simulation starts this far (m) before the first pose of the approach sweep at which the
// open gripper touches an object (or before the grasp pose when it touches none on the way): the
// objects settle on their supports for at least ~0.15 s before the fingers reach anything.
constexpr double kApproachLeadIn = 0.02;
// Highest order of CPodes' BDF method. Orders 1 and 2 are A-stable; the higher ones are not, and
// on the contacts' lightly damped stiff modes they failed and shrank steps (docs/benchmarks.md).
constexpr int kMaxBdfOrder = 2;

// ---------------------------------------------------------------------------------------------
// FCL pre-checks: the open gripper of the one model and the scene as internal/gripper_shapes.hpp
// builds them (the data generator's clearance checks use the same).

std::string name_of(const TrialWorld& scene, std::size_t i) { return internal::object_name(scene.objects[i]); }

std::string mm(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f mm", metres * 1000);
  return buf;
}

// ---------------------------------------------------------------------------------------------
// Simbody: the prescribed palm path and the finger controller.

/// A straight segment from a to b over [t0, t0 + duration], timed with the minimum-jerk profile
/// s = 10u^3 - 15u^4 + 6u^5 so that velocity and acceleration are continuous at the phase changes
/// (the mean speed is the configured speed).
struct Segment {
  SimTK::Vec3 a, b;
  double t0 = 0, duration = 1;
};

struct PalmPath {
  std::vector<Segment> segments;  ///< in time order; the palm rests at the ends between them

  /// The time at which segment `k` has covered `share` (0..1) of its way.
  double time_at(std::size_t k, double share) const {
    const Segment& seg = segments[k];
    double lo = 0, hi = 1;  // the profile is monotonic: bisect on u
    for (int i = 0; i < 50; ++i) {
      const double u = 0.5 * (lo + hi);
      (u * u * u * (10 - 15 * u + 6 * u * u) < share ? lo : hi) = u;
    }
    return seg.t0 + 0.5 * (lo + hi) * seg.duration;
  }

  void eval(double t, SimTK::Vec3& p, SimTK::Vec3& v, SimTK::Vec3& acc) const {
    p = segments.front().a;
    v = acc = SimTK::Vec3(0);
    for (const auto& s : segments) {
      if (t <= s.t0) break;
      const SimTK::Vec3 d = s.b - s.a;
      if (t >= s.t0 + s.duration) {
        p = s.b;
        continue;
      }
      const double u = (t - s.t0) / s.duration;
      const double u2 = u * u, u3 = u2 * u;
      const double pos = u3 * (10 - 15 * u + 6 * u2);
      const double vel = 30 * u2 * (1 - 2 * u + u2) / s.duration;
      const double accel = 60 * u * (1 - 3 * u + 2 * u2) / (s.duration * s.duration);
      p = s.a + pos * d;
      v = vel * d;
      acc = accel * d;
      return;
    }
  }
};

/// Prescribes the palm's Translation mobilizer (q = p_F, the TCP in the grasp-rotated F frame).
class PalmMotion : public SimTK::Motion::Custom::Implementation {
 public:
  /// `path` is shared with the trial, which moves the lift earlier when the fingers have stalled.
  PalmMotion(std::shared_ptr<const PalmPath> path, const SimTK::Rotation& R_GF) : path_(std::move(path)), R_FG_(~R_GF) {}
  Implementation* clone() const override { return new PalmMotion(*this); }
  SimTK::Motion::Level getLevel(const SimTK::State&) const override { return SimTK::Motion::Position; }
  void calcPrescribedPosition(const SimTK::State& s, int nq, SimTK::Real* q) const override {
    write(s, 0, nq, q);
  }
  void calcPrescribedPositionDot(const SimTK::State& s, int nq, SimTK::Real* qdot) const override {
    write(s, 1, nq, qdot);
  }
  void calcPrescribedPositionDotDot(const SimTK::State& s, int nq, SimTK::Real* qdotdot) const override {
    write(s, 2, nq, qdotdot);
  }

 private:
  void write(const SimTK::State& s, int derivative, int nq, SimTK::Real* out) const {
    SimTK::Vec3 p, v, a;
    path_->eval(s.getTime(), p, v, a);
    const SimTK::Vec3 w = R_FG_ * (derivative == 0 ? p : derivative == 1 ? v : a);
    for (int i = 0; i < nq && i < 3; ++i) out[i] = w[i];
  }
  std::shared_ptr<const PalmPath> path_;
  SimTK::Rotation R_FG_;
};

/// Drives the two finger sliders: open PD before t_close, force-capped closing afterwards.
class FingerController : public SimTK::Force::Custom::Implementation {
 public:
  struct Params {
    double open_q = 0.04;       ///< m, |q| of each finger when open (max_opening / 2)
    double t_close = 0;         ///< s, closing starts here
    double cap = 5;             ///< N, force limit
    double close_speed = 0.1;   ///< m/s per finger
  };
  FingerController(const SimTK::MobilizedBody::Slider& near, const SimTK::MobilizedBody::Slider& far, Params p)
      : near_(near), far_(far), p_(p) {}

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    apply(s, near_, -1, mobility_forces);
    apply(s, far_, +1, mobility_forces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  /// side: -1 for the near finger (q <= 0), +1 for the far one (q >= 0).
  void apply(const SimTK::State& s, const SimTK::MobilizedBody::Slider& finger, double side,
             SimTK::Vector& mobility_forces) const {
    const double q = finger.getOneQ(s, 0), u = finger.getOneU(s, 0);
    double f;
    if (s.getTime() < p_.t_close) {
      f = kOpenStiffness * (side * p_.open_q - q) - kOpenDamping * u;
    } else {
      const double gain = kSpeedGainTimesCap * p_.cap / p_.close_speed;
      f = gain * (-side * p_.close_speed - u);
    }
    f = std::clamp(f, -p_.cap, p_.cap);
    finger.applyOneMobilityForce(s, 0, f, mobility_forces);
  }
  SimTK::MobilizedBody::Slider near_, far_;
  Params p_;
};

/// The free gripper's drive: the palm on a prescribed Translation whose F frame carries the grasp
/// rotation, along the approach and straight up at TrialConfig's speeds (minimum-jerk timing).
class LineDrive final : public internal::PalmDrive {
 public:
  LineDrive(const Eigen::Isometry3d& T_world_grasp, const GripperConfig& g, const TrialConfig& cfg)
      : R_GF_(to_simtk_rotation(T_world_grasp.linear())), offset_(g.pregrasp_offset) {
    const Eigen::Vector3d p_grasp = T_world_grasp.translation();
    const Eigen::Vector3d p_pre = p_grasp - g.pregrasp_offset * T_world_grasp.linear().col(2);
    const Eigen::Vector3d p_lift = p_grasp + g.lift_height * Eigen::Vector3d::UnitZ();
    const double t_approach = g.pregrasp_offset / cfg.approach_speed;
    path_->segments.push_back({to_simtk(p_pre), to_simtk(p_grasp), 0.0, t_approach});
    path_->segments.push_back(
        {to_simtk(p_grasp), to_simtk(p_lift), t_approach + cfg.close_time, g.lift_height / cfg.lift_speed});
  }
  double approach_time(double travelled) const override {
    return path_->time_at(0, std::clamp(travelled / offset_, 0.0, 1.0));
  }
  double approach_duration() const override { return path_->segments[0].duration; }
  double lift_duration() const override { return path_->segments[1].duration; }
  void set_lift_start(double t) override { path_->segments[1].t0 = t; }
  SimTK::MobilizedBody mount(SimTK::SimbodyMatterSubsystem& matter, const SimTK::Body::Rigid& palm) override {
    palm_ = SimTK::MobilizedBody::Translation(matter.Ground(), SimTK::Transform(R_GF_), palm, SimTK::Transform());
    SimTK::Motion::Custom(palm_, new PalmMotion(path_, R_GF_));
    return palm_;
  }
  double push_force(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s) const override {
    SimTK::Vector mobility;
    matter.findMotionForces(s, mobility);
    return palm_.getMyPartU(s, mobility).norm();
  }

 private:
  SimTK::Rotation R_GF_;
  double offset_;
  std::shared_ptr<PalmPath> path_ = std::make_shared<PalmPath>();
  SimTK::MobilizedBody::Translation palm_;
};

/// The world with only the objects within reach of the gripper anywhere on its way from the
/// pre-grasp pose through the grasp to the lifted pose (object and gripper as bounding spheres).
/// Objects the open fingers can touch on their way in stay free bodies; the rest (`fixed`) only
/// get in the way and are welded.
TrialWorld reachable_part(const TrialWorld& world, const Eigen::Isometry3d& T_world_grasp, const GripperConfig& g,
                          const GripperGeometry& open, double free_margin, std::vector<SceneObject>& fixed) {
  const Eigen::Vector3d grasp = T_world_grasp.translation();
  const Eigen::Vector3d pre = grasp - g.pregrasp_offset * T_world_grasp.linear().col(2);
  const Eigen::Vector3d lift = grasp + g.lift_height * Eigen::Vector3d::UnitZ();
  const double reach = Eigen::Vector3d(0.5 * g.max_opening + g.finger_thickness, 0.5 * std::max(g.palm_width, g.finger_width),
                                       g.finger_length + g.palm_depth)
                           .norm();
  const auto distance_to_segment = [](const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d ab = b - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    return (a + t * ab - p).norm();
  };
  // The open fingers (the one gripper model) and the space between them, swept from the pre-grasp
  // pose to the grasp, grown by free_margin.
  GripperBox fingers{open.near_finger.min, open.far_finger.max};
  fingers.min.z() -= g.pregrasp_offset;
  fingers = fingers.inflated(free_margin);
  const Eigen::AlignedBox3d swept(fingers.min, fingers.max);
  TrialWorld near;  // the world without its objects; those within reach are added below
  near.support_z = world.support_z;
  near.parts = world.parts;
  near.table_plane = world.table_plane;
  for (std::size_t i = 0; i < world.objects.size(); ++i) {
    const SceneObject& o = world.objects[i];
    const Eigen::AlignedBox3f b = o.mesh.bounds();
    const Eigen::Vector3d centre = (o.T_world_object * b.center()).cast<double>();
    const double radius = 0.5 * b.sizes().norm();
    const double d = std::min(distance_to_segment(centre, pre, grasp), distance_to_segment(centre, grasp, lift));
    // Free only where the fingers can touch it: the object's bounding box in the grasp frame
    // (x closing, z approach) comes within free_margin of the box the open fingers sweep from the
    // pre-grasp pose to the grasp.
    const Eigen::Isometry3d T_grasp_object = T_world_grasp.inverse() * o.T_world_object.cast<double>();
    Eigen::AlignedBox3d in_grasp;
    for (const auto& v : o.mesh.vertices) in_grasp.extend(T_grasp_object * v.cast<double>());
    if (swept.intersects(in_grasp)) {
      near.objects.push_back(o);
      near.support_of.push_back(world.support_of[i]);
    } else if (d <= radius + reach + 0.02) {
      fixed.push_back(o);
    }
  }
  return near;
}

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
                    const GripperGeometry& boxes, const TrialConfig& cfg, double approach_start,
                    internal::PalmDrive& drive) {
  using namespace SimTK;
  namespace Eigen = ::Eigen;  // not SimTK::Eigen (clang finds both)
  internal::ContactWorld world(cfg.transition_velocity);
  MultibodySystem& system = world.system;
  SimbodyMatterSubsystem& matter = world.matter;
  GeneralForceSubsystem& forces = world.forces;
  const ContactMaterial material(cfg.contact_stiffness, cfg.contact_dissipation, cfg.static_friction,
                                 cfg.dynamic_friction, 0);
  // An object's own friction (static; dynamic keeps the default ratio) where it has one.
  const auto friction_of = [&](const SceneObject* o) {
    const double us = o && o->friction > 0 ? o->friction : cfg.static_friction;
    return std::pair<double, double>(us, us * cfg.dynamic_friction / cfg.static_friction);
  };
  const auto material_of = [&](const SceneObject& o) {
    const auto [us, ud] = friction_of(&o);
    return ContactMaterial(cfg.contact_stiffness, cfg.contact_dissipation, us, ud, 0);
  };
  // Surfaces that never move share one clique: no contact among them is ever computed.
  const ContactCliqueId static_clique = ContactSurface::createNewContactClique();
  const ContactCliqueId gripper_clique = ContactSurface::createNewContactClique();

  // Supports: HalfSpace occupies x > 0 with outward normal -x in its own frame; a rotation of
  // +90 deg about y maps -x to +z, so the solid is z < height. With a table plane every body
  // touches it; otherwise a support's half-space touches only the objects standing on it (the
  // others join its clique), never the gripper.
  std::vector<ContactCliqueId> support_clique(scene.support_z.size());
  for (std::size_t k = 0; k < scene.support_z.size(); ++k) {
    const bool used = std::find(scene.support_of.begin(), scene.support_of.end(), static_cast<int>(k)) !=
                      scene.support_of.end();
    if (!used && !(scene.table_plane && k == 0)) continue;
    ContactSurface plane(ContactGeometry::HalfSpace(), material);
    plane.joinClique(static_clique);
    if (!scene.table_plane) {
      support_clique[k] = ContactSurface::createNewContactClique();
      plane.joinClique(support_clique[k]);
    }
    matter.Ground().updBody().addContactSurface(Transform(Rotation(Pi / 2, YAxis), Vec3(0, 0, scene.support_z[k])), plane);
  }
  const auto join_other_supports = [&](ContactSurface& surface, int own_support) {
    for (std::size_t k = 0; k < support_clique.size(); ++k) {
      if (support_clique[k].isValid() && static_cast<int>(k) != own_support) surface.joinClique(support_clique[k]);
    }
  };

  // What the fingers touch (internal::FingerContact, below): every object, free or welded, with
  // the contact meshes its body has and a point-contact material of the same values.
  const auto point_material = [&](const SceneObject* o) {
    internal::PointContactMaterial m;
    m.stiffness = cfg.contact_stiffness;
    m.thickness = cfg.contact_thickness;
    m.dissipation = cfg.contact_dissipation;
    std::tie(m.static_friction, m.dynamic_friction) = friction_of(o);
    m.transition_velocity = cfg.transition_velocity;
    return m;
  };
  std::vector<internal::FingerContact::Object> touchable;

  SimOutcome out;
  // Objects: free bodies with mesh contact surfaces.
  std::vector<MobilizedBody::Free> objects;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const Eigen::AlignedBox3f b = o.mesh.bounds();
    const Vec3 com = to_simtk(b.center().cast<double>());
    const Vec3 half = to_simtk(0.5 * b.sizes().cast<double>());
    const double mass = o.mass > 0 ? o.mass : cfg.object_mass;
    Body::Rigid body(MassProperties(mass, com, UnitInertia::brick(half).shiftFromCentroid(-com)));
    auto parts = internal::contact_meshes(o.mesh);  // a convex decomposition: one per part
    for (const auto& geometry : parts) {
      ContactSurface surface(geometry, material_of(o), cfg.contact_thickness);
      join_other_supports(surface, scene.support_of[i]);
      body.addContactSurface(Transform(), surface);
    }
    out.mesh_faces += static_cast<int>(o.mesh.triangles.size());
    objects.emplace_back(matter.Ground(), Transform(), body, Transform());
    touchable.push_back({objects.back(), &o.mesh, std::move(parts), point_material(&o)});
  }
  // Objects out of the fingers' reach are obstacles welded where they stand: no dynamics, and no
  // resting contact with their support to integrate.
  for (const auto& o : fixed) {
    const Eigen::Isometry3d T = o.T_world_object.cast<double>();
    Body::Rigid body(MassProperties(cfg.object_mass, Vec3(0), UnitInertia(1)));
    auto parts = internal::contact_meshes(o.mesh);
    for (const auto& geometry : parts) {
      body.addContactSurface(Transform(),
                             ContactSurface(geometry, material_of(o), cfg.contact_thickness).joinClique(static_clique));
    }
    const MobilizedBody::Weld weld(matter.Ground(), Transform(to_simtk_rotation(T.linear()), to_simtk(T.translation())),
                                   body, Transform());
    touchable.push_back({weld, &o.mesh, std::move(parts), point_material(&o)});
  }

  // Gripper: the palm carried by the drive, from the pre-grasp pose at t = 0.
  const double t_approach = drive.approach_duration();
  const double t_close = t_approach;
  double t_lift = t_close + cfg.close_time;
  drive.set_lift_start(t_lift);
  const double lift_duration = drive.lift_duration();
  const double t_start = drive.approach_time(std::clamp(approach_start, 0.0, g.pregrasp_offset));

  // The palm only ever meets an object in a jam: Simbody's mesh contact. The fingers' contact is
  // internal::FingerContact below.
  Body::Rigid palm_body(MassProperties(kPalmMass, to_simtk(boxes.palm.centre()),
                                       UnitInertia::brick(to_simtk(0.5 * boxes.palm.size()))
                                           .shiftFromCentroid(-to_simtk(boxes.palm.centre()))));
  {
    ContactSurface surface(contact_mesh(make_box(boxes.palm.size().cast<float>())), material, cfg.contact_thickness);
    surface.joinClique(gripper_clique);
    join_other_supports(surface, -1);
    palm_body.addContactSurface(Transform(to_simtk(boxes.palm.centre())), surface);
  }
  MobilizedBody palm = drive.mount(matter, palm_body);

  // Fingers: sliders along the palm's x axis, q = x of the finger's inner (pad) face; the finger's
  // box is centred at finger_centre(side) in its body frame.
  const auto finger_centre = [&](double side) {
    return Eigen::Vector3d(side * 0.5 * g.finger_thickness, 0, boxes.far_finger.centre().z());
  };
  const auto finger = [&](double side) {
    const Vec3 c = to_simtk(finger_centre(side));
    Body::Rigid body(MassProperties(kFingerMass, c,
                                    UnitInertia::brick(to_simtk(0.5 * boxes.far_finger.size())).shiftFromCentroid(-c)));
    return MobilizedBody::Slider(palm, Transform(), body, Transform());
  };
  MobilizedBody::Slider near_finger = finger(-1), far_finger = finger(+1);
  std::vector<internal::FingerContact::Finger> pads = {{near_finger, finger_centre(-1), boxes.far_finger.size()},
                                                       {far_finger, finger_centre(+1), boxes.far_finger.size()}};
  auto* finger_contact = new internal::FingerContact(
      std::move(pads), std::move(touchable), cfg.finger_contact_spacing, point_material(nullptr),
      scene.table_plane ? scene.support_z[0] : std::numeric_limits<double>::quiet_NaN());
  Force::Custom(forces, finger_contact);  // owns finger_contact
  // The fingers start (and are held before closing) at the approach opening; the end stops are
  // the fully open and the fully closed gripper.
  const double open_q = 0.5 * boxes.opening, stop_q = 0.5 * g.max_opening;
  Force::MobilityLinearStop(forces, near_finger, MobilizerQIndex(0), kStopStiffness, kStopDissipation, -stop_q, 0);
  Force::MobilityLinearStop(forces, far_finger, MobilizerQIndex(0), kStopStiffness, kStopDissipation, 0, stop_q);
  FingerController::Params params;
  params.open_q = open_q;
  params.t_close = t_close;
  params.cap = g.close_force;
  params.close_speed = open_q / (kCloseFraction * cfg.close_time);
  Force::Custom(forces, new FingerController(near_finger, far_finger, params));

  // Initial state.
  State state = system.realizeTopology();
  state.setTime(t_start);
  out.sim_start = t_start;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Eigen::Isometry3d T = scene.objects[i].T_world_object.cast<double>();
    objects[i].setQToFitTransform(state, Transform(to_simtk_rotation(T.linear()), to_simtk(T.translation())));
  }
  near_finger.setOneQ(state, 0, -open_q);
  far_finger.setOneQ(state, 0, open_q);
  system.realize(state, Stage::Position);
  std::vector<double> z0(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) z0[i] = objects[i].getBodyOriginLocation(state)[2];

  internal::FreeStateIntegrator::Options integration;
  integration.accuracy = cfg.integrator_accuracy;
  integration.max_step = cfg.max_step;
  integration.max_order = kMaxBdfOrder;
  integration.step_limit = std::max(1, cfg.max_steps / kStepLimitShare);
  internal::FreeStateIntegrator integrator(system, state, integration);

  using Clock = std::chrono::steady_clock;
  const auto sim_start = Clock::now();
  auto phase_start = sim_start;
  int phase = 0;
  // Integrates to time t in chunks of kBudgetCheckInterval, checking the budget after every
  // step_to() and, when `stop` is given, asking it after every chunk whether the phase is over.
  enum class Advanced { To, Stopped, Overrun };  // Overrun: out.overrun is set
  const auto advance = [&](double t, const std::function<bool()>& stop = {}) {
    while (integrator.time() < t) {
      const double chunk = std::min(t, integrator.time() + kBudgetCheckInterval);
      while (integrator.time() < chunk) {
        integrator.step_to(chunk);
        const int steps = integrator.steps();
        const double wall = std::chrono::duration<double>(Clock::now() - sim_start).count();
        if (steps >= cfg.max_steps || integrator.evaluations() >= cfg.max_realizations ||
            (cfg.max_wall_time_s > 0 && wall >= cfg.max_wall_time_s)) {
          out.overrun = true;
          out.overrun_phase = phase;
          out.sim_time = integrator.time();
          return Advanced::Overrun;
        }
      }
      if (stop && stop()) return Advanced::Stopped;
    }
    return Advanced::To;
  };
  int steps_before = 0;
  const auto end_phase = [&](int done) {
    State s = integrator.state();
    system.realize(s, Stage::Dynamics);
    out.contacts[done] = world.contact.getNumContactForces(s) + finger_contact->count_touching_pairs(s);
    out.steps[done] = integrator.steps() - steps_before;
    steps_before = integrator.steps();
    out.realizations = integrator.evaluations();
    out.wall_s[done] = std::chrono::duration<double>(Clock::now() - phase_start).count();
    phase_start = Clock::now();
  };
  const auto width = [&](const State& s) { return far_finger.getOneQ(s, 0) - near_finger.getOneQ(s, 0); };
  const auto overran = [&]() {
    end_phase(phase);
    out.final_width = width(integrator.state());
    return out;
  };
  // Approach, watching how hard the prescribed motion has to push (the arm's force).
  const auto motion_force = [&](const State& s) {
    State a = s;
    system.realize(a, Stage::Acceleration);
    return drive.push_force(matter, a);
  };
  const int approach_reports = std::max(1, static_cast<int>(std::ceil(t_approach / kApproachReport)));
  for (int k = 1; k <= approach_reports; ++k) {
    if (t_approach * k / approach_reports <= t_start) continue;
    if (advance(t_approach * k / approach_reports) == Advanced::Overrun) return overran();
    out.max_approach_force = std::max(out.max_approach_force, motion_force(integrator.state()));
    if (out.max_approach_force > cfg.approach_force_limit) {  // the arm would have stopped here
      end_phase(0);
      out.jammed = true;
      out.final_width = width(integrator.state());
      out.sim_time = integrator.time();
      return out;
    }
  }
  end_phase(0);
  phase = 1;
  // Close until the fingers have stalled (on the object, or fully closed at their stop) or
  // close_time has passed; the lift starts then, as a gripper that reports "grasped" would let it.
  int still = 0;
  const auto stalled = [&] {
    const State& s = integrator.state();
    const bool slow = integrator.time() >= t_close + kMinCloseTime &&
                      std::abs(near_finger.getOneU(s, 0)) < kStallSpeed &&
                      std::abs(far_finger.getOneU(s, 0)) < kStallSpeed;
    still = slow ? still + 1 : 0;
    return still >= kStallChecks && integrator.time() < t_lift;
  };
  const Advanced closed = advance(t_lift, stalled);
  if (closed == Advanced::Overrun) return overran();
  if (closed == Advanced::Stopped) {
    // Move the lift to now. The integrator may have stepped past the reported time: start the
    // lift after the furthest time it has evaluated, so the path it has seen stays the same.
    t_lift = std::max(integrator.time(), integrator.advanced_time());
    drive.set_lift_start(t_lift);
  }
  const double t_end = t_lift + lift_duration + cfg.hold_time;
  end_phase(1);
  phase = 2;
  if (width(integrator.state()) <= g.min_closed_width) {
    out.closed_fully = true;
    out.final_width = width(integrator.state());
    out.sim_time = integrator.time();
    return out;
  }
  // Lift and hold. Fingers that close fully on the way have lost the object: the trial is decided
  // (a gripper reports "closed, nothing held" and the arm stops), so it ends there.
  const Advanced lift = advance(t_end, [&] { return width(integrator.state()) <= g.min_closed_width; });
  if (lift == Advanced::Overrun) return overran();
  out.dropped = lift == Advanced::Stopped;
  end_phase(2);
  State final_state = integrator.state();
  system.realize(final_state, Stage::Position);
  out.final_width = width(final_state);
  out.sim_time = integrator.time();
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Transform X = objects[i].getBodyTransform(final_state);
    const double rise = X.p()[2] - z0[i];
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& v : scene.objects[i].mesh.vertices) lowest = std::min(lowest, (X * Vec3(v.x(), v.y(), v.z()))[2]);
    const double clearance = lowest - scene.support_z[static_cast<std::size_t>(scene.support_of[i])];
    const bool lifted = rise > 0.5 * g.lift_height && clearance > kTableClearance;
    // Report the highest-rising lifted object; without one, the highest-rising object at all.
    const bool better = lifted ? (out.lifted < 0 || rise > out.best_rise) : (out.lifted < 0 && rise > out.best_rise);
    if (lifted) ++out.lifted_count;
    if (better) {
      out.best_rise = rise;
      out.best_clearance = clearance;
      if (lifted) out.lifted = static_cast<int>(i);
    }
  }
  return out;
}

}  // namespace

namespace internal {

TrialWorld world_of(const TabletopScene& scene) {
  TrialWorld w;
  w.objects = scene.objects;
  w.support_of.assign(scene.objects.size(), 0);
  w.support_z = {scene.table_height};
  w.parts = static_parts(scene);
  w.table_plane = true;
  return w;
}

TrialWorld world_of(const DomesticScene& scene) {
  TrialWorld w;
  w.objects = scene.objects;
  for (const std::size_t k : scene.support_of) w.support_of.push_back(static_cast<int>(k));
  for (const auto& s : scene.furniture.supports) w.support_z.push_back(s.centre.z());
  w.parts = static_parts(scene);
  return w;
}

TrialResult run_trial(const TrialWorld& scene, const Eigen::Isometry3d& T_world_grasp, double width,
                      const GripperConfig& gripper, const TrialConfig& config, PalmDrive* drive) {
  const auto start = std::chrono::steady_clock::now();
  if (!config.validate()) throw std::invalid_argument("run_grasp_trial: invalid TrialConfig");
  if (const auto errors = gripper.validate(); !errors.empty()) {
    throw std::invalid_argument("run_grasp_trial: invalid GripperConfig: " + errors.front());
  }
  TrialResult result;
  const auto finish = [&](TrialOutcome outcome, std::string detail) {
    result.outcome = outcome;
    result.detail = std::move(detail);
    result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  };

  // (a) Geometric pre-checks with the open gripper.
  const internal::ObjectModels cs = internal::object_models(scene.objects);
  const GripperGeometry open = GripperGeometry::approaching(gripper);
  const internal::GripperShapes shapes(open);
  const Eigen::Vector3d approach = T_world_grasp.linear().col(2);
  Eigen::Isometry3d T_pre = T_world_grasp;
  T_pre.translation() -= gripper.pregrasp_offset * approach;
  if (const auto* part = internal::part_hit(shapes, T_pre, scene.parts)) {
    return finish(TrialOutcome::ApproachCollides, "pre-grasp pose collides with " + part->name);
  }
  for (std::size_t i = 0; i < cs.models.size(); ++i) {
    if (internal::gripper_hits(shapes, T_pre, *cs.models[i], cs.T_world[i])) {
      return finish(TrialOutcome::ApproachCollides, "pre-grasp pose collides with " + name_of(scene, i));
    }
  }
  // The sweep also finds where the open gripper first touches an object: physics starts shortly
  // before that (nothing happens to the scene on the way there).
  const int steps = std::max(1, static_cast<int>(std::ceil(gripper.pregrasp_offset / internal::kApproachSweepStep)));
  double first_touch = gripper.pregrasp_offset;  // m from the pre-grasp pose
  for (int k = 1; k <= steps; ++k) {
    Eigen::Isometry3d T = T_pre;
    const double travelled = gripper.pregrasp_offset * k / steps;
    T.translation() += travelled * approach;
    if (const auto* part = internal::part_hit(shapes, T, scene.parts)) {
      return finish(TrialOutcome::ApproachCollides, "approach hits " + part->name + " " +
                                                        mm(gripper.pregrasp_offset - travelled) + " before the grasp");
    }
    for (std::size_t i = 0; i < cs.models.size() && first_touch == gripper.pregrasp_offset; ++i) {
      if (internal::gripper_hits(shapes, T, *cs.models[i], cs.T_world[i])) first_touch = gripper.pregrasp_offset * (k - 1) / steps;
    }
  }
  const double approach_start = std::max(0.0, first_touch - kApproachLeadIn);
  // Furniture between the open fingers is what they would close on (a board's edge, a leg).
  for (const auto& part : scene.parts) {
    if (internal::between_hits(shapes, T_world_grasp, *part.geometry, part.T_world)) {
      return finish(TrialOutcome::GraspedFurniture, "the fingers close on " + part.name);
    }
  }
  Eigen::Isometry3d T_retreat = T_world_grasp;
  T_retreat.translation().z() += gripper.lift_height;
  if (const auto* part = internal::part_hit(shapes, T_retreat, scene.parts)) {
    return finish(TrialOutcome::RetreatCollides, "retreat pose collides with " + part->name);
  }
  for (std::size_t i = 0; i < cs.models.size(); ++i) {
    if (internal::between_hits(shapes, T_world_grasp, *cs.models[i], cs.T_world[i])) continue;  // being grasped
    if (internal::gripper_hits(shapes, T_retreat, *cs.models[i], cs.T_world[i])) {
      return finish(TrialOutcome::RetreatCollides, "retreat pose collides with " + name_of(scene, i));
    }
  }

  // (b) Physics, with only the objects the gripper can reach: the others cannot move, and every
  // mesh body costs simulation time.
  std::vector<SceneObject> fixed;
  const TrialWorld near = reachable_part(scene, T_world_grasp, gripper, open, config.free_object_margin, fixed);
  SimOutcome sim;
  try {
    LineDrive line(T_world_grasp, gripper, config);
    sim = simulate(near, fixed, gripper, open, config, approach_start, drive ? *drive : line);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("run_grasp_trial: simulation failed: ") + e.what());
  }
  result.final_width = sim.final_width;
  result.integrator_steps = sim.steps[0] + sim.steps[1] + sim.steps[2];
  result.force_evaluations = sim.realizations;
  result.sim_time_s = sim.sim_time;
  result.sim_start_s = sim.sim_start;

  // (c) Outcome.
  char text[384];
  std::snprintf(text, sizeof text, " (proposed width %.1f mm, peak approach force %.1f N)", width * 1000,
                sim.max_approach_force);
  std::string proposed = text;
  std::snprintf(text, sizeof text,
                " [%zu free, %zu fixed; sim %.2f-%.2f s: %d/%d/%d steps, %.2f/%.2f/%.2f s wall, %d/%d/%d contacts, %d "
                "faces, %d realizations]",
                near.objects.size(), fixed.size(), sim.sim_start, sim.sim_time, sim.steps[0], sim.steps[1], sim.steps[2],
                sim.wall_s[0], sim.wall_s[1], sim.wall_s[2], sim.contacts[0], sim.contacts[1], sim.contacts[2],
                sim.mesh_faces, sim.realizations);
  proposed += text;
  if (sim.overrun) {
    static const char* const kPhase[] = {"approach", "close", "lift"};
    std::snprintf(text, sizeof text,
                  "simulation budget exceeded in the %s at t = %.2f s (limits: %d steps, %d realizations, %.1f s wall)",
                  kPhase[sim.overrun_phase], sim.sim_time, config.max_steps, config.max_realizations,
                  config.max_wall_time_s);
    return finish(TrialOutcome::Overrun, text + proposed);
  }
  if (sim.jammed) {
    std::snprintf(text, sizeof text, "approach jammed at t = %.2f s: the arm had to push with %.1f N (limit %.1f N)",
                  sim.sim_time, sim.max_approach_force, config.approach_force_limit);
    return finish(TrialOutcome::ApproachCollides, text + proposed);
  }
  if (sim.closed_fully) {
    return finish(TrialOutcome::FailedToGrasp, "fingers closed fully, width " + mm(sim.final_width) + proposed);
  }
  if (sim.dropped || sim.final_width <= gripper.min_closed_width) {
    std::snprintf(text, sizeof text, "fingers closed fully during the lift at t = %.2f s, width ", sim.sim_time);
    return finish(TrialOutcome::FailedToGrasp, text + mm(sim.final_width) + proposed);
  }
  if (sim.lifted < 0) {
    return finish(TrialOutcome::FailedToGrasp,
                  sim.best_rise == -std::numeric_limits<double>::infinity()
                      ? "no object in the scene" + proposed
                      : "nothing lifted: best rise " + mm(sim.best_rise) + ", lowest point " + mm(sim.best_clearance) +
                            " above the table, width " + mm(sim.final_width) + proposed);
  }
  result.object_id = near.objects[static_cast<std::size_t>(sim.lifted)].id;
  std::string detail = "lifted " + name_of(near, static_cast<std::size_t>(sim.lifted)) + " by " +
                       mm(sim.best_rise) + ", width " + mm(sim.final_width) + proposed;
  if (sim.lifted_count > 1) detail += "; " + std::to_string(sim.lifted_count) + " objects lifted";
  return finish(TrialOutcome::Success, detail);
}

}  // namespace internal

TrialResult run_grasp_trial(const TabletopScene& scene, const Eigen::Isometry3d& T_world_grasp, double width,
                            const GripperConfig& gripper, const TrialConfig& config) {
  return internal::run_trial(internal::world_of(scene), T_world_grasp, width, gripper, config, nullptr);
}

TrialResult run_grasp_trial(const DomesticScene& scene, const Eigen::Isometry3d& T_world_grasp, double width,
                            const GripperConfig& gripper, const TrialConfig& config) {
  return internal::run_trial(internal::world_of(scene), T_world_grasp, width, gripper, config, nullptr);
}

}  // namespace graspd::sim
