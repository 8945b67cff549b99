#include "graspd/sim/grasp_trial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Simbody.h>

#include "graspd/common/gripper.hpp"
#include "internal/gripper_shapes.hpp"
#include "internal/physics_geometry.hpp"
#include "internal/trial.hpp"
#include "internal/trial_simulation.hpp"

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

// The simulation starts this far (m) before the first pose of the approach sweep at which the
// open gripper touches an object (or before the grasp pose when it touches none on the way): the
// objects settle on their supports for at least ~0.15 s before the fingers reach anything.
constexpr double kApproachLeadIn = 0.02;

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
// Simbody: the prescribed palm path of the free gripper.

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
  int solid = -1;  // which of the gripper's parts touches, for the detail
  const auto with = [&solid] { return std::string(" (") + internal::solid_name(solid) + ")"; };
  if (const auto* part = internal::part_hit(shapes, T_pre, scene.parts, &solid)) {
    return finish(TrialOutcome::ApproachCollides, "pre-grasp pose collides with " + part->name + with());
  }
  for (std::size_t i = 0; i < cs.models.size(); ++i) {
    if (internal::gripper_hits(shapes, T_pre, *cs.models[i], cs.T_world[i], &solid)) {
      return finish(TrialOutcome::ApproachCollides, "pre-grasp pose collides with " + name_of(scene, i) + with());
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
    if (const auto* part = internal::part_hit(shapes, T, scene.parts, &solid)) {
      return finish(TrialOutcome::ApproachCollides, "approach hits " + part->name + with() + " " +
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
  if (const auto* part = internal::part_hit(shapes, T_retreat, scene.parts, &solid)) {
    return finish(TrialOutcome::RetreatCollides, "retreat pose collides with " + part->name + with());
  }
  for (std::size_t i = 0; i < cs.models.size(); ++i) {
    if (internal::between_hits(shapes, T_world_grasp, *cs.models[i], cs.T_world[i])) continue;  // being grasped
    if (internal::gripper_hits(shapes, T_retreat, *cs.models[i], cs.T_world[i], &solid)) {
      return finish(TrialOutcome::RetreatCollides, "retreat pose collides with " + name_of(scene, i) + with());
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
