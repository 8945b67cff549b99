#include "internal/trial_simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include <Simbody.h>

#include "internal/finger_contact.hpp"
#include "internal/free_state_integrator.hpp"
#include "internal/physics_geometry.hpp"

namespace graspd::sim::internal {
namespace {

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
// Highest order of CPodes' BDF method. Orders 1 and 2 are A-stable; the higher ones are not, and
// on the contacts' lightly damped stiff modes they failed and shrank steps (docs/benchmarks.md).
constexpr int kMaxBdfOrder = 2;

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

/// The trial's multibody system: the supports, the objects (free within the gripper's reach,
/// welded beyond it), the palm on its drive, and the two fingers with their contact, controller
/// and end stops; with the drive's timing of the phases.
struct TrialSystem {
  TrialSystem(const TrialWorld& scene, const std::vector<SceneObject>& fixed, const GripperConfig& g,
              const GripperGeometry& boxes, const TrialConfig& cfg, double approach_start, PalmDrive& drive);

  ContactWorld world;
  std::vector<SimTK::MobilizedBody::Free> objects;  ///< one per scene.objects
  SimTK::MobilizedBody::Slider near_finger, far_finger;
  FingerContact* finger_contact = nullptr;  ///< owned by world.forces
  double open_q = 0;                        ///< m, |q| of each finger at the approach opening
  double t_approach = 0, t_close = 0, t_lift = 0, lift_duration = 0, t_start = 0;  ///< s
  int mesh_faces = 0;  ///< triangles of the free objects' contact meshes
};

TrialSystem::TrialSystem(const TrialWorld& scene, const std::vector<SceneObject>& fixed, const GripperConfig& g,
                         const GripperGeometry& boxes, const TrialConfig& cfg, double approach_start,
                         PalmDrive& drive)
    : world(cfg.transition_velocity) {
  using namespace SimTK;
  namespace Eigen = ::Eigen;  // not SimTK::Eigen (clang finds both)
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
    matter.Ground().updBody().addContactSurface(Transform(Rotation(Pi / 2, YAxis), Vec3(0, 0, scene.support_z[k])),
                                                plane);
  }
  const auto join_other_supports = [&](ContactSurface& surface, int own_support) {
    for (std::size_t k = 0; k < support_clique.size(); ++k) {
      if (support_clique[k].isValid() && static_cast<int>(k) != own_support) surface.joinClique(support_clique[k]);
    }
  };

  // What the fingers touch (FingerContact, below): every object, free or welded, with the contact
  // meshes its body has and a point-contact material of the same values.
  const auto point_material = [&](const SceneObject* o) {
    PointContactMaterial m;
    m.stiffness = cfg.contact_stiffness;
    m.thickness = cfg.contact_thickness;
    m.dissipation = cfg.contact_dissipation;
    std::tie(m.static_friction, m.dynamic_friction) = friction_of(o);
    m.transition_velocity = cfg.transition_velocity;
    return m;
  };
  std::vector<FingerContact::Object> touchable;

  // Objects: free bodies with mesh contact surfaces.
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const Eigen::AlignedBox3f b = o.mesh.bounds();
    const Vec3 com = to_simtk(b.center().cast<double>());
    const Vec3 half = to_simtk(0.5 * b.sizes().cast<double>());
    const double mass = o.mass > 0 ? o.mass : cfg.object_mass;
    Body::Rigid body(MassProperties(mass, com, UnitInertia::brick(half).shiftFromCentroid(-com)));
    auto parts = contact_meshes(o.mesh);  // a convex decomposition: one per part
    for (const auto& geometry : parts) {
      ContactSurface surface(geometry, material_of(o), cfg.contact_thickness);
      join_other_supports(surface, scene.support_of[i]);
      body.addContactSurface(Transform(), surface);
    }
    mesh_faces += static_cast<int>(o.mesh.triangles.size());
    objects.emplace_back(matter.Ground(), Transform(), body, Transform());
    touchable.push_back({objects.back(), &o.mesh, std::move(parts), point_material(&o)});
  }
  // Objects out of the fingers' reach are obstacles welded where they stand: no dynamics, and no
  // resting contact with their support to integrate.
  for (const auto& o : fixed) {
    const Eigen::Isometry3d T = o.T_world_object.cast<double>();
    Body::Rigid body(MassProperties(cfg.object_mass, Vec3(0), UnitInertia(1)));
    auto parts = contact_meshes(o.mesh);
    for (const auto& geometry : parts) {
      body.addContactSurface(Transform(),
                             ContactSurface(geometry, material_of(o), cfg.contact_thickness).joinClique(static_clique));
    }
    const MobilizedBody::Weld weld(matter.Ground(), Transform(to_simtk_rotation(T.linear()), to_simtk(T.translation())),
                                   body, Transform());
    touchable.push_back({weld, &o.mesh, std::move(parts), point_material(&o)});
  }

  // Gripper: the palm carried by the drive, from the pre-grasp pose at t = 0.
  t_approach = drive.approach_duration();
  t_close = t_approach;
  t_lift = t_close + cfg.close_time;
  drive.set_lift_start(t_lift);
  lift_duration = drive.lift_duration();
  t_start = drive.approach_time(std::clamp(approach_start, 0.0, g.pregrasp_offset));

  // The palm only ever meets an object in a jam: Simbody's mesh contact. The fingers' contact is
  // FingerContact below.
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
  near_finger = finger(-1);
  far_finger = finger(+1);
  std::vector<FingerContact::Finger> pads = {{near_finger, finger_centre(-1), boxes.far_finger.size()},
                                             {far_finger, finger_centre(+1), boxes.far_finger.size()}};
  finger_contact = new FingerContact(std::move(pads), std::move(touchable), cfg.finger_contact_spacing,
                                     point_material(nullptr),
                                     scene.table_plane ? scene.support_z[0] : std::numeric_limits<double>::quiet_NaN());
  Force::Custom(forces, finger_contact);  // owns finger_contact
  // The fingers start (and are held before closing) at the approach opening; the end stops are
  // the fully open and the fully closed gripper.
  open_q = 0.5 * boxes.opening;
  const double stop_q = 0.5 * g.max_opening;
  Force::MobilityLinearStop(forces, near_finger, MobilizerQIndex(0), kStopStiffness, kStopDissipation, -stop_q, 0);
  Force::MobilityLinearStop(forces, far_finger, MobilizerQIndex(0), kStopStiffness, kStopDissipation, 0, stop_q);
  FingerController::Params params;
  params.open_q = open_q;
  params.t_close = t_close;
  params.cap = g.close_force;
  params.close_speed = open_q / (kCloseFraction * cfg.close_time);
  Force::Custom(forces, new FingerController(near_finger, far_finger, params));
}

/// Which object the fingers lifted by the end of the hold (`z0`: each object's height at the start):
/// the highest-rising lifted one, else the highest-rising one at all.
void measure_lift(const TrialWorld& scene, const std::vector<SimTK::MobilizedBody::Free>& objects,
                  const SimTK::State& final_state, const std::vector<double>& z0, const GripperConfig& g,
                  SimOutcome& out) {
  using SimTK::Transform;
  using SimTK::Vec3;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Transform X = objects[i].getBodyTransform(final_state);
    const double rise = X.p()[2] - z0[i];
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& v : scene.objects[i].mesh.vertices) lowest = std::min(lowest, (X * Vec3(v.x(), v.y(), v.z()))[2]);
    const double clearance = lowest - scene.support_z[static_cast<std::size_t>(scene.support_of[i])];
    const bool lifted = rise > 0.5 * g.lift_height && clearance > kTableClearance;
    const bool better = lifted ? (out.lifted < 0 || rise > out.best_rise) : (out.lifted < 0 && rise > out.best_rise);
    if (lifted) ++out.lifted_count;
    if (better) {
      out.best_rise = rise;
      out.best_clearance = clearance;
      if (lifted) out.lifted = static_cast<int>(i);
    }
  }
}

}  // namespace

SimOutcome simulate(const TrialWorld& scene, const std::vector<SceneObject>& fixed, const GripperConfig& g,
                    const GripperGeometry& boxes, const TrialConfig& cfg, double approach_start, PalmDrive& drive) {
  using namespace SimTK;
  namespace Eigen = ::Eigen;  // not SimTK::Eigen (clang finds both)
  TrialSystem sys(scene, fixed, g, boxes, cfg, approach_start, drive);
  MultibodySystem& system = sys.world.system;
  const SimbodyMatterSubsystem& matter = sys.world.matter;
  auto& objects = sys.objects;
  const MobilizedBody::Slider& near_finger = sys.near_finger;
  const MobilizedBody::Slider& far_finger = sys.far_finger;
  const double open_q = sys.open_q, t_approach = sys.t_approach, t_close = sys.t_close, t_start = sys.t_start;
  const double lift_duration = sys.lift_duration;
  double t_lift = sys.t_lift;
  SimOutcome out;
  out.mesh_faces = sys.mesh_faces;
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

  FreeStateIntegrator::Options integration;
  integration.accuracy = cfg.integrator_accuracy;
  integration.max_step = cfg.max_step;
  integration.max_order = kMaxBdfOrder;
  integration.step_limit = std::max(1, cfg.max_steps / kStepLimitShare);
  FreeStateIntegrator integrator(system, state, integration);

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
    out.contacts[done] = sys.world.contact.getNumContactForces(s) + sys.finger_contact->count_touching_pairs(s);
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
  measure_lift(scene, objects, final_state, z0, g, out);
  return out;
}

}  // namespace graspd::sim::internal
