#include "graspd/sim/settle.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <Simbody.h>

#include "graspd/sim/tabletop.hpp"
#include "internal/physics_geometry.hpp"

namespace graspd::sim {

std::vector<std::string> SettleConfig::validate() const {
  std::vector<std::string> errors;
  const auto positive = [&](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0)) errors.push_back(std::string(name) + " must be positive and finite");
  };
  const auto non_negative = [&](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0)) errors.push_back(std::string(name) + " must be finite and >= 0");
  };
  positive(duration, "settle duration");
  positive(max_linear_speed, "max_linear_speed");
  positive(max_angular_speed, "max_angular_speed");
  non_negative(rest_time, "rest_time");
  positive(sample_interval, "sample_interval");
  non_negative(drop_height, "drop_height");
  non_negative(intersection_tolerance, "intersection_tolerance");
  non_negative(support_tolerance, "support_tolerance");
  positive(object_mass, "object_mass");
  non_negative(dynamic_friction, "dynamic_friction");
  if (!(static_friction >= dynamic_friction)) errors.push_back("static_friction must be >= dynamic_friction");
  positive(contact_stiffness, "contact_stiffness");
  non_negative(contact_dissipation, "contact_dissipation");
  positive(contact_thickness, "contact_thickness");
  positive(contact_max_edge, "contact_max_edge");
  non_negative(angular_damping, "angular_damping");
  positive(integrator_accuracy, "integrator_accuracy");
  if (integrator_accuracy >= 1) errors.push_back("integrator_accuracy must be < 1");
  positive(max_step, "max_step");
  positive(transition_velocity, "transition_velocity");
  return errors;
}

std::string SettleOutcome::verdict() const {
  std::string reasons;
  const auto add = [&](bool flag, const char* reason) {
    if (flag) reasons += (reasons.empty() ? "" : ", ") + std::string(reason);
  };
  add(moving, "moving");
  add(left_workspace, "left the workspace");
  add(below_support, "below the support");
  add(intersects, "intersects");
  return reasons.empty() ? "accepted" : reasons;
}

namespace {

using internal::FclMesh;

// Integrator steps allowed per stepTo(); CPodes' default (500) is too few for contact transients.
constexpr int kInternalStepLimit = 100000;
// m, margin around a free object's reach within which obstacles take part in the physics.
constexpr double kObstacleMargin = 0.02;

/// The mesh scaled about its bounding-box centre so that each half-size shrinks by `by` (at most
/// to a tenth): the lowest point of a resting object rises by at least `by`.
TriangleMesh shrunk(const TriangleMesh& mesh, double by) {
  const Eigen::AlignedBox3f b = mesh.bounds();
  const Eigen::Vector3f centre = b.center(), half = 0.5f * b.sizes();
  Eigen::Vector3f scale = Eigen::Vector3f::Ones();
  for (int i = 0; i < 3; ++i) {
    if (half[i] > 0) scale[i] = std::max(0.1f, (half[i] - static_cast<float>(by)) / half[i]);
  }
  TriangleMesh out = mesh;
  for (auto& v : out.vertices) v = centre + (v - centre).cwiseProduct(scale);
  return out;
}

/// An object's FCL meshes for the intersection tests, shrunk by the tolerance it may sink into the
/// furniture and by half of it for other objects (two objects together sink in by the tolerance).
struct CollisionObject {
  std::shared_ptr<FclMesh> against_furniture, against_objects;
  Eigen::Isometry3d T_world = Eigen::Isometry3d::Identity();
};

/// find_intersecting for the first `checked` objects (the rest only as obstacles).
std::vector<bool> intersecting(const std::vector<SceneObject>& objects, const std::vector<TriangleMesh>& furniture,
                               double tolerance, std::size_t checked) {
  checked = std::min(checked, objects.size());
  std::vector<CollisionObject> c;
  for (const auto& o : objects) {
    c.push_back({internal::fcl_mesh(shrunk(o.mesh, tolerance)), internal::fcl_mesh(shrunk(o.mesh, 0.5 * tolerance)),
                 o.T_world_object.cast<double>()});
  }
  std::vector<std::shared_ptr<FclMesh>> parts;
  for (const auto& part : furniture) parts.push_back(internal::fcl_mesh(part));
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  std::vector<bool> hit(checked, false);
  for (std::size_t i = 0; i < checked; ++i) {
    for (const auto& part : parts) hit[i] = hit[i] || internal::collide(*c[i].against_furniture, c[i].T_world, *part, identity);
    for (std::size_t j = i + 1; j < objects.size(); ++j) {
      const bool news = !hit[i] || (j < checked && !hit[j]);  // the pair could still change a verdict
      if (news && internal::collide(*c[i].against_objects, c[i].T_world, *c[j].against_objects, c[j].T_world)) {
        hit[i] = true;
        if (j < checked) hit[j] = true;
      }
    }
  }
  return hit;
}

std::unique_ptr<SimTK::Integrator> make_integrator(const SimTK::MultibodySystem& system, SettleIntegrator kind) {
  switch (kind) {
    case SettleIntegrator::RungeKuttaMerson: return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
    case SettleIntegrator::SemiExplicitEuler2: return std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
    case SettleIntegrator::CpodesBdf: break;
  }
  return std::make_unique<SimTK::CPodesIntegrator>(system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
}

/// The bounding sphere of an object in the world (centre, radius).
std::pair<Eigen::Vector3d, double> bounding_sphere(const SceneObject& o) {
  const Eigen::AlignedBox3f b = o.mesh.bounds();
  return {(o.T_world_object * b.center()).cast<double>(), 0.5 * b.sizes().norm()};
}

struct Motion {
  std::vector<Eigen::Isometry3d> T_world;
  std::vector<double> linear_speed, angular_speed;
  double sim_time = 0;
};

Motion simulate(const std::vector<SceneObject>& objects, const SupportSurface& support,
                const std::vector<SceneObject>& obstacles, const SettleConfig& cfg) {
  using namespace SimTK;
  namespace Eigen = ::Eigen;  // not SimTK::Eigen (clang finds both)
  using internal::to_simtk;
  internal::ContactWorld world(cfg.transition_velocity);
  MultibodySystem& system = world.system;
  SimbodyMatterSubsystem& matter = world.matter;
  const auto material = [&](const SceneObject& o) {
    const double mu_s = o.friction > 0 ? o.friction : cfg.static_friction;
    const double mu_d = cfg.static_friction > 0 ? mu_s * cfg.dynamic_friction / cfg.static_friction : 0.0;
    return ContactMaterial(cfg.contact_stiffness, cfg.contact_dissipation, mu_s, mu_d, 0);
  };
  const ContactMaterial support_material(cfg.contact_stiffness, cfg.contact_dissipation, cfg.static_friction,
                                         cfg.dynamic_friction, 0);
  // Everything that cannot move is one clique: no contact forces between welded things to compute.
  const ContactCliqueId fixed = ContactSurface::createNewContactClique();
  world.add_floor(support.centre.z(), ContactSurface(ContactGeometry::HalfSpace(), support_material).joinClique(fixed));

  std::vector<MobilizedBody::Free> bodies;
  std::vector<std::pair<Eigen::Vector3d, double>> reach;
  for (const auto& o : objects) {
    const Eigen::AlignedBox3f b = o.mesh.bounds();
    const Vec3 com = to_simtk(b.center().cast<double>());
    const Vec3 half = to_simtk(0.5 * b.sizes().cast<double>());
    Body::Rigid body(MassProperties(o.mass > 0 ? o.mass : cfg.object_mass, com,
                                    UnitInertia::brick(half).shiftFromCentroid(-com)));
    for (const auto& geometry : internal::contact_meshes(o.mesh, cfg.contact_max_edge)) {
      body.addContactSurface(Transform(), ContactSurface(geometry, material(o), cfg.contact_thickness));
    }
    bodies.emplace_back(matter.Ground(), Transform(), body, Transform());
    if (cfg.angular_damping > 0) {
      for (int k = 0; k < 3; ++k) {  // a Free mobilizer's first three u are its angular velocity
        Force::MobilityLinearDamper(world.forces, bodies.back(), MobilizerUIndex(k), cfg.angular_damping);
      }
    }
    // Falling over moves the centre by up to the object's radius, plus the radius itself.
    const auto [centre, radius] = bounding_sphere(o);
    reach.emplace_back(centre, 2 * radius + kObstacleMargin);
  }
  // Obstacles out of reach stay out of the physics (an object sliding that far is rejected by the
  // intersection test anyway).
  for (const auto& o : obstacles) {
    const auto sphere = bounding_sphere(o);  // (a lambda may not capture a structured binding in C++17)
    const bool near = std::any_of(reach.begin(), reach.end(), [&](const auto& r) {
      return (r.first - sphere.first).norm() < r.second + sphere.second;
    });
    if (!near) continue;
    Body::Rigid body(MassProperties(1, Vec3(0), UnitInertia(1)));
    for (const auto& geometry : internal::contact_meshes(o.mesh, cfg.contact_max_edge)) {
      body.addContactSurface(Transform(),
                             ContactSurface(geometry, material(o), cfg.contact_thickness).joinClique(fixed));
    }
    MobilizedBody::Weld(matter.Ground(), to_simtk(o.T_world_object.cast<double>()), body, Transform());
  }

  State state = system.realizeTopology();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    bodies[i].setQToFitTransform(state, to_simtk(objects[i].T_world_object.cast<double>()));
  }
  const auto integrator = make_integrator(system, cfg.integrator);
  integrator->setAccuracy(cfg.integrator_accuracy);
  integrator->setMaximumStepSize(cfg.max_step);
  integrator->setInternalStepLimit(kInternalStepLimit);
  TimeStepper stepper(system, *integrator);
  stepper.initialize(state);

  Motion m;
  m.T_world.resize(bodies.size());
  m.linear_speed.resize(bodies.size());
  m.angular_speed.resize(bodies.size());
  const auto measure = [&](const State& s) {
    system.realize(s, Stage::Velocity);
    bool resting = true;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      m.linear_speed[i] = bodies[i].getBodyOriginVelocity(s).norm();
      m.angular_speed[i] = bodies[i].getBodyAngularVelocity(s).norm();
      resting &= m.linear_speed[i] <= cfg.max_linear_speed && m.angular_speed[i] <= cfg.max_angular_speed;
    }
    return resting;
  };
  const int samples = std::max(1, static_cast<int>(std::ceil(cfg.duration / cfg.sample_interval - 1e-9)));
  double resting_since = std::numeric_limits<double>::quiet_NaN();
  for (int k = 1; k <= samples; ++k) {
    const double t = std::min(cfg.duration, k * cfg.sample_interval);
    stepper.stepTo(t);
    if (!measure(integrator->getState())) {
      resting_since = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    if (std::isnan(resting_since)) resting_since = t;
    if (cfg.rest_time > 0 && t - resting_since >= cfg.rest_time - 1e-9) break;
  }
  const State& end = integrator->getState();
  m.sim_time = end.getTime();
  for (std::size_t i = 0; i < bodies.size(); ++i) m.T_world[i] = internal::from_simtk(bodies[i].getBodyTransform(end));
  return m;
}

bool inside(const SupportSurface& support, const Eigen::Vector3d& p_world) {
  const Eigen::Vector2d local =
      Eigen::Rotation2Dd(-support.yaw) * (p_world.head<2>() - support.centre.head<2>());
  return std::abs(local.x()) <= 0.5 * support.size.x() && std::abs(local.y()) <= 0.5 * support.size.y();
}

}  // namespace

std::vector<bool> find_intersecting(const std::vector<SceneObject>& objects, const std::vector<TriangleMesh>& furniture,
                                    double tolerance) {
  return intersecting(objects, furniture, tolerance, objects.size());
}

SettleReport settle_objects(const std::vector<SceneObject>& objects, const SupportSurface& support,
                            const std::vector<SceneObject>& obstacles, const std::vector<TriangleMesh>& furniture,
                            const SettleConfig& config) {
  const auto start = std::chrono::steady_clock::now();
  if (const auto errors = config.validate(); !errors.empty()) {
    throw std::invalid_argument("settle_objects: invalid SettleConfig: " + errors.front());
  }
  SettleReport report;
  if (objects.empty()) return report;
  Motion motion;
  try {
    motion = simulate(objects, support, obstacles, config);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("settle_objects: simulation failed: ") + e.what());
  }
  report.sim_time = motion.sim_time;

  // Intersection tests on the final poses, among the settled objects and against the obstacles.
  std::vector<SceneObject> all = objects;
  for (std::size_t i = 0; i < objects.size(); ++i) all[i].T_world_object = motion.T_world[i].cast<float>();
  all.insert(all.end(), obstacles.begin(), obstacles.end());
  const std::vector<bool> intersects = intersecting(all, furniture, config.intersection_tolerance, objects.size());

  for (std::size_t i = 0; i < objects.size(); ++i) {
    SettleOutcome out;
    out.T_world_object = motion.T_world[i].cast<float>();
    out.linear_speed = motion.linear_speed[i];
    out.angular_speed = motion.angular_speed[i];
    out.moving = out.linear_speed > config.max_linear_speed || out.angular_speed > config.max_angular_speed;
    const Eigen::AlignedBox3f world = objects[i].mesh.transformed(out.T_world_object).bounds();
    out.left_workspace = !inside(support, world.center().cast<double>());
    out.below_support = world.min().z() < support.centre.z() - config.support_tolerance;
    out.intersects = intersects[i];
    report.objects.push_back(out);
  }
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace graspd::sim
