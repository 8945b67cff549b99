#include "graspd/sim/arm_executor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Simbody.h>
#include <fcl/broadphase/broadphase_collision_manager.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "graspd/common/gripper.hpp"
#include "graspd/kinematics/robot_geometry.hpp"
#include "graspd/sim/furniture.hpp"
#include "internal/gripper_shapes.hpp"
#include "internal/physics_geometry.hpp"
#include "internal/trial.hpp"

namespace graspd::sim {

namespace {

using internal::to_simtk;

// m a link may move between two checks of the arm against the scene.
constexpr double kSweepStep = 0.005;
// How far the motion may miss the grasp (IK's tolerance is far tighter): m and rad.
constexpr double kGraspPositionTolerance = 0.005;
constexpr double kGraspAngleTolerance = 0.05;
// rad (m) the parts of a motion may differ where they join.
constexpr double kJoinTolerance = 0.01;
// kg, for a link of the chain the URDF gives no mass (its motion is prescribed: the mass only
// loads the reaction forces).
constexpr double kMasslessLink = 0.01;

/// Cubic Hermite interpolation of one joint of a trajectory (positions and velocities at its
/// points): position, velocity or acceleration (derivative 0, 1, 2) at time t, held at the ends.
double hermite(const kinematics::JointTrajectory& trajectory, Eigen::Index joint, double t, int derivative) {
  const auto& points = trajectory.points;
  if (t <= points.front().time) return derivative == 0 ? points.front().position[joint] : 0.0;
  if (t >= points.back().time) return derivative == 0 ? points.back().position[joint] : 0.0;
  const auto after = std::upper_bound(points.begin(), points.end(), t,
                                      [](double time, const kinematics::TrajectoryPoint& p) { return time < p.time; });
  const auto& a = *(after - 1);
  const auto& b = *after;
  const double h = b.time - a.time;
  if (h <= 0) return derivative == 0 ? b.position[joint] : 0.0;
  const double s = (t - a.time) / h;
  const double p0 = a.position[joint], p1 = b.position[joint];
  const double m0 = h * a.velocity[joint], m1 = h * b.velocity[joint];
  switch (derivative) {
    case 0:
      return (2 * s * s * s - 3 * s * s + 1) * p0 + (s * s * s - 2 * s * s + s) * m0 +
             (-2 * s * s * s + 3 * s * s) * p1 + (s * s * s - s * s) * m1;
    case 1:
      return ((6 * s * s - 6 * s) * p0 + (3 * s * s - 4 * s + 1) * m0 + (-6 * s * s + 6 * s) * p1 +
              (3 * s * s - 2 * s) * m1) / h;
    default:
      return ((12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1) / (h * h);
  }
}

/// The arm's joint positions over the trial's time: the approach from t = 0, held at its end until
/// the lift starts, then the lift.
struct ArmSchedule {
  kinematics::JointTrajectory approach, lift;
  double lift_start = 0;

  double joint(Eigen::Index j, double t, int derivative) const {
    if (t <= approach.duration() || t <= lift_start) return hermite(approach, j, t, derivative);
    return hermite(lift, j, t - lift_start, derivative);
  }
  Eigen::VectorXd positions(double t) const {
    Eigen::VectorXd q(approach.points.front().position.size());
    for (Eigen::Index j = 0; j < q.size(); ++j) q[j] = joint(j, t, 0);
    return q;
  }
};

/// Prescribes one joint's mobilizer (one q) from the schedule the trial shares with the drive.
class JointMotion : public SimTK::Motion::Custom::Implementation {
 public:
  JointMotion(std::shared_ptr<const ArmSchedule> schedule, Eigen::Index joint)
      : schedule_(std::move(schedule)), joint_(joint) {}
  Implementation* clone() const override { return new JointMotion(*this); }
  SimTK::Motion::Level getLevel(const SimTK::State&) const override { return SimTK::Motion::Position; }
  void calcPrescribedPosition(const SimTK::State& s, int, SimTK::Real* q) const override {
    q[0] = schedule_->joint(joint_, s.getTime(), 0);
  }
  void calcPrescribedPositionDot(const SimTK::State& s, int, SimTK::Real* qdot) const override {
    qdot[0] = schedule_->joint(joint_, s.getTime(), 1);
  }
  void calcPrescribedPositionDotDot(const SimTK::State& s, int, SimTK::Real* qdotdot) const override {
    qdotdot[0] = schedule_->joint(joint_, s.getTime(), 2);
  }

 private:
  std::shared_ptr<const ArmSchedule> schedule_;
  Eigen::Index joint_;
};

/// A link's mass properties from the URDF (about the link's origin, in its frame).
struct LinkInertia {
  double mass = kMasslessLink;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity() * 1e-6;  ///< about the centre of mass, link frame
};

/// Links: the collision shapes of a link (RobotGeometry's), as FCL geometry with a bounding sphere.
struct LinkCollision {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Isometry3d T_link_shape = Eigen::Isometry3d::Identity();
  double radius = 0;
};

}  // namespace

struct ArmExecutor::Impl {
  Impl(kinematics::RobotDescription r, kinematics::RobotGeometry g, const GripperConfig& gc, const TrialConfig& tc)
      : robot(std::move(r)), geometry(std::move(g)), gripper(gc), trial(tc) {}
  kinematics::RobotDescription robot;
  kinematics::RobotGeometry geometry;
  GripperConfig gripper;
  TrialConfig trial;
  std::vector<LinkInertia> inertia;                ///< per joint of the chain: the link it moves
  std::vector<std::vector<LinkCollision>> shapes;  ///< per link of geometry.links()
  Eigen::VectorXd joint_speed_bound;               ///< per joint: m any link point moves per rad (m)
  Eigen::Isometry3d T_last_tcp = Eigen::Isometry3d::Identity();  ///< the TCP in the last joint's frame
  std::optional<kinematics::KinematicChain> camera;  ///< base link to the camera frame

  TrialResult run(const internal::TrialWorld& world, const GraspCommand& command) const;
  std::string invalid_motion(const ArmMotion& motion, const Eigen::Isometry3d& T_world_grasp) const;
  std::string arm_collision(const internal::TrialWorld& world, const ArmMotion& motion,
                            const Eigen::Isometry3d& T_world_grasp) const;
};

namespace {

/// Carries the palm on the arm: a multibody from the URDF's chain, its joints prescribed by the
/// schedule, the palm welded at the TCP.
class ArmDrive final : public internal::PalmDrive {
 public:
  ArmDrive(const kinematics::KinematicChain& chain, const std::vector<LinkInertia>& inertia,
           const Eigen::Isometry3d& T_last_tcp, const ArmMotion& motion)
      : chain_(chain), inertia_(inertia), T_last_tcp_(T_last_tcp), T_world_base_(motion.T_world_base),
        schedule_(std::make_shared<ArmSchedule>()) {
    schedule_->approach = motion.approach;
    schedule_->lift = motion.lift;
    schedule_->lift_start = motion.approach.duration();
  }
  double approach_time(double travelled) const override {
    const auto tcp = [&](double t) -> Eigen::Vector3d { return chain_.forward(schedule_->positions(t)).translation(); };
    const Eigen::Vector3d start = tcp(0);
    double lo = 0, hi = approach_duration();  // a straight line: the distance grows with t
    for (int i = 0; i < 40; ++i) {
      const double t = 0.5 * (lo + hi);
      ((tcp(t) - start).norm() < travelled ? lo : hi) = t;
    }
    return 0.5 * (lo + hi);
  }
  double approach_duration() const override { return schedule_->approach.duration(); }
  double lift_duration() const override { return schedule_->lift.duration(); }
  void set_lift_start(double t) override { schedule_->lift_start = t; }

  SimTK::MobilizedBody mount(SimTK::SimbodyMatterSubsystem& matter, const SimTK::Body::Rigid& palm) override {
    using namespace SimTK;
    namespace Eigen = ::Eigen;  // not SimTK::Eigen (clang finds both)
    MobilizedBody parent = matter.Ground();
    Transform X_parent_joint = to_simtk(T_world_base_);
    const auto& joints = chain_.joints();
    for (size_t j = 0; j < joints.size(); ++j) {
      const auto& joint = joints[j];
      const LinkInertia& in = inertia_[j];
      const Vec3 com = to_simtk(in.com);
      const Mat33 I(in.inertia(0, 0), in.inertia(0, 1), in.inertia(0, 2), in.inertia(1, 0), in.inertia(1, 1),
                    in.inertia(1, 2), in.inertia(2, 0), in.inertia(2, 1), in.inertia(2, 2));
      const Body::Rigid body(MassProperties(in.mass, com, Inertia(I).shiftFromMassCenter(com, in.mass)));
      const bool prismatic = joint.type == kinematics::Joint::Type::Prismatic;
      // Simbody's pin turns about z, its slider moves along x: frames with that axis on the joint's.
      const CoordinateAxis along = prismatic ? CoordinateAxis(XAxis) : CoordinateAxis(ZAxis);
      const Rotation R_joint_axis(UnitVec3(to_simtk(joint.axis)), along);
      const Transform X_PF = X_parent_joint * to_simtk(joint.T_previous_joint) * Transform(R_joint_axis);
      const Transform X_BM(R_joint_axis);
      MobilizedBody link = prismatic ? MobilizedBody(MobilizedBody::Slider(parent, X_PF, body, X_BM))
                                     : MobilizedBody(MobilizedBody::Pin(parent, X_PF, body, X_BM));
      Motion::Custom(link, new JointMotion(schedule_, static_cast<Eigen::Index>(j)));
      parent = link;
      X_parent_joint = Transform();
    }
    palm_ = MobilizedBody::Weld(parent, to_simtk(T_last_tcp_), palm, Transform());
    return palm_;
  }
  double push_force(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s) const override {
    SimTK::Vector_<SimTK::SpatialVec> reactions;
    matter.calcMobilizerReactionForces(s, reactions);
    return reactions[palm_.getMobilizedBodyIndex()][1].norm();
  }

 private:
  const kinematics::KinematicChain& chain_;
  const std::vector<LinkInertia>& inertia_;
  Eigen::Isometry3d T_last_tcp_;
  Eigen::Isometry3d T_world_base_;
  std::shared_ptr<ArmSchedule> schedule_;
  SimTK::MobilizedBody::Weld palm_;
};

std::vector<LinkInertia> chain_inertia(const kinematics::RobotDescription& robot) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(robot.urdf_path);
  if (!model) throw std::runtime_error(robot.urdf_path + ": not a URDF");
  std::vector<LinkInertia> out;
  for (const auto& joint : robot.chain.joints()) {
    LinkInertia in;
    const auto urdf_joint = model->getJoint(joint.name);
    const auto link = urdf_joint ? model->getLink(urdf_joint->child_link_name) : nullptr;
    if (link && link->inertial && link->inertial->mass > 0) {
      const urdf::Inertial& i = *link->inertial;
      double x, y, z, w;
      i.origin.rotation.getQuaternion(x, y, z, w);
      const Eigen::Matrix3d R = Eigen::Quaterniond(w, x, y, z).toRotationMatrix();
      Eigen::Matrix3d I;
      I << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
      in.mass = i.mass;
      in.com = Eigen::Vector3d(i.origin.position.x, i.origin.position.y, i.origin.position.z);
      in.inertia = R * I * R.transpose();
    }
    out.push_back(in);
  }
  return out;
}

LinkCollision collision_of(const kinematics::LinkShape& s) {
  LinkCollision c;
  c.T_link_shape = s.T_link_shape;
  switch (s.kind) {
    case kinematics::LinkShape::Kind::Box:
      c.geometry = std::make_shared<fcl::Boxd>(s.size);
      c.radius = 0.5 * s.size.norm();
      break;
    case kinematics::LinkShape::Kind::Cylinder:
      c.geometry = std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
      c.radius = std::hypot(s.size.x(), 0.5 * s.size.y());
      break;
    case kinematics::LinkShape::Kind::Sphere:
      c.geometry = std::make_shared<fcl::Sphered>(s.size.x());
      c.radius = s.size.x();
      break;
  }
  return c;
}

/// Something the arm may hit, with its world bounding box.
struct Obstacle {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Isometry3d T_world;
  Eigen::AlignedBox3d bounds;
  std::string name;
  bool held = false;  ///< an object between the open fingers at the grasp: lifted with the gripper
};

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

}  // namespace

std::string ArmExecutor::Impl::invalid_motion(const ArmMotion& m, const Eigen::Isometry3d& T_world_grasp) const {
  const auto names = robot.chain.joint_names();
  const auto dof = static_cast<Eigen::Index>(names.size());
  const std::pair<const char*, const kinematics::JointTrajectory*> parts[] = {
      {"to the pre-grasp posture", &m.to_pregrasp}, {"approach", &m.approach}, {"lift", &m.lift}};
  for (const auto& [what, t] : parts) {
    if (t->joint_names != names) {
      return std::string("the ") + what + " trajectory is not for the planning group's joints";
    }
    if (t->points.empty()) return std::string("the ") + what + " trajectory has no points";
    for (const auto& p : t->points) {
      if (p.position.size() != dof || p.velocity.size() != dof || !p.position.allFinite() || !p.velocity.allFinite()) {
        return std::string("the ") + what + " trajectory has a point without a finite position and velocity per joint";
      }
    }
  }
  const auto joins = [](const kinematics::JointTrajectory& a, const kinematics::JointTrajectory& b) {
    return (a.points.back().position - b.points.front().position).cwiseAbs().maxCoeff() <= kJoinTolerance;
  };
  if (!joins(m.to_pregrasp, m.approach) || !joins(m.approach, m.lift)) return "the trajectories do not join";
  const Eigen::Isometry3d T_at = m.T_world_base * robot.chain.forward(m.approach.points.back().position);
  const double miss = (T_at.translation() - T_world_grasp.translation()).norm();
  // A parallel jaw turned 180 deg about its approach holds the same grasp: the arm may end either way.
  const Eigen::Matrix3d flipped = flipped_about_approach(T_world_grasp).linear();
  const double turn = std::min(Eigen::AngleAxisd(T_at.linear().transpose() * T_world_grasp.linear()).angle(),
                               Eigen::AngleAxisd(T_at.linear().transpose() * flipped).angle());
  if (miss > kGraspPositionTolerance || turn > kGraspAngleTolerance) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the approach ends %.1f mm and %.1f deg from the grasp", 1e3 * miss,
                  turn * 180 / M_PI);
    return buf;
  }
  return {};
}

std::string ArmExecutor::Impl::arm_collision(const internal::TrialWorld& world, const ArmMotion& m,
                                             const Eigen::Isometry3d& T_world_grasp) const {
  std::vector<Obstacle> obstacles;
  const auto add = [&](std::shared_ptr<fcl::CollisionGeometryd> shape, const Eigen::Isometry3d& T,
                       std::string name, bool held) {
    fcl::CollisionObjectd object(shape, T);
    object.computeAABB();
    const fcl::AABBd& box = object.getAABB();
    obstacles.push_back({std::move(shape), T, Eigen::AlignedBox3d(box.min_, box.max_), std::move(name), held});
  };
  for (const auto& part : world.parts) add(part.geometry, part.T_world, part.name, false);
  const internal::ObjectModels models = internal::object_models(world.objects);
  const internal::GripperShapes open(GripperGeometry::approaching(gripper));
  for (size_t i = 0; i < world.objects.size(); ++i) {
    const bool held = internal::between_hits(open, T_world_grasp, *models.models[i], models.T_world[i]);
    add(models.models[i], models.T_world[i], internal::object_name(world.objects[i]), held);
  }
  const auto& links = geometry.links();
  // The first obstacle a link hits at q; tool links only where `with_tool`, held objects only
  // where not `lifting`.
  const auto hit = [&](const Eigen::VectorXd& q, bool with_tool, bool lifting) -> std::string {
    const std::vector<Eigen::Isometry3d> poses = geometry.link_poses(q);
    for (size_t l = 0; l < links.size(); ++l) {
      if (!with_tool && geometry.on_tool(l)) continue;
      for (const LinkCollision& shape : shapes[l]) {
        const Eigen::Isometry3d T = m.T_world_base * poses[l] * shape.T_link_shape;
        for (const Obstacle& o : obstacles) {
          if (lifting && o.held) continue;
          if (o.bounds.exteriorDistance(T.translation()) > shape.radius) continue;
          if (!internal::collide(*shape.geometry, T, *o.geometry, o.T_world)) continue;
          char at[96];
          std::snprintf(at, sizeof at, " (the link's shape centred at %.3f %.3f %.3f in the world)",
                        T.translation().x(), T.translation().y(), T.translation().z());
          return links[l] + " hits " + o.name + at;
        }
      }
    }
    return {};
  };
  const std::pair<const char*, const kinematics::JointTrajectory*> parts[] = {
      {"on the way to the pre-grasp pose", &m.to_pregrasp}, {"on the approach", &m.approach}, {"on the lift", &m.lift}};
  for (int k = 0; k < 3; ++k) {
    const auto& points = parts[k].second->points;
    for (size_t i = 0; i < points.size(); ++i) {
      const Eigen::VectorXd& to = points[i].position;
      const Eigen::VectorXd& from = i == 0 ? to : points[i - 1].position;
      const double travel = joint_speed_bound.dot((to - from).cwiseAbs());
      const int steps = i == 0 ? 1 : std::max(1, static_cast<int>(std::ceil(travel / kSweepStep)));
      for (int s = 1; s <= steps; ++s) {
        const double u = double(s) / steps;
        const std::string what = hit(from + u * (to - from), k == 0, k == 2);
        if (!what.empty()) {
          const double t = i == 0 ? points[0].time : points[i - 1].time + u * (points[i].time - points[i - 1].time);
          return what + " " + parts[k].first + ", " + seconds(t) + " into it";
        }
      }
    }
  }
  return {};
}

TrialResult ArmExecutor::Impl::run(const internal::TrialWorld& world, const GraspCommand& command) const {
  const auto start = std::chrono::steady_clock::now();
  const auto refuse = [&](TrialOutcome outcome, std::string why) {
    TrialResult r;
    r.outcome = outcome;
    r.detail = std::move(why);
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  };
  if (!command.arm) return refuse(TrialOutcome::Unreachable, "no arm motion was planned to the grasp");
  if (auto why = invalid_motion(*command.arm, command.T_world_grasp); !why.empty()) {
    return refuse(TrialOutcome::Unreachable, "the arm motion cannot be executed: " + why);
  }
  if (auto what = arm_collision(world, *command.arm, command.T_world_grasp); !what.empty()) {
    return refuse(TrialOutcome::ArmCollides, what);
  }
  ArmDrive drive(robot.chain, inertia, T_last_tcp, *command.arm);
  TrialResult r = internal::run_trial(world, command.T_world_grasp, command.width, gripper, trial, &drive);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

tl::expected<ArmExecutor, std::string> ArmExecutor::create(const kinematics::RobotDescription& robot,
                                                           const GripperConfig& gripper, const TrialConfig& trial) {
  auto geometry = kinematics::RobotGeometry::load(robot);
  if (!geometry) return tl::make_unexpected(geometry.error());
  if (!trial.validate()) return tl::make_unexpected("invalid TrialConfig");
  if (const auto errors = gripper.validate(); !errors.empty()) return tl::make_unexpected(errors.front());
  auto impl = std::make_unique<Impl>(robot, std::move(*geometry), gripper, trial);
  try {
    impl->inertia = chain_inertia(robot);
  } catch (const std::exception& e) {
    return tl::make_unexpected(e.what());
  }
  const auto& links = impl->geometry.links();
  const int dof = robot.chain.dof();
  impl->joint_speed_bound = Eigen::VectorXd::Zero(dof);
  for (size_t l = 0; l < links.size(); ++l) {
    std::vector<LinkCollision> shapes;
    for (const auto& s : impl->geometry.shapes(l)) shapes.push_back(collision_of(s));
    impl->shapes.push_back(std::move(shapes));
    for (int j = 0; j < dof; ++j) {
      impl->joint_speed_bound[j] = std::max(impl->joint_speed_bound[j], impl->geometry.speed_bound(l, j));
    }
  }
  // At q = 0 every joint's motion is the identity: the TCP is the joints' fixed offsets and the last
  // one's offset to the TCP.
  Eigen::Isometry3d T_joints = Eigen::Isometry3d::Identity();
  for (const auto& joint : robot.chain.joints()) T_joints = T_joints * joint.T_previous_joint;
  impl->T_last_tcp = T_joints.inverse() * robot.chain.forward(Eigen::VectorXd::Zero(dof));
  if (!robot.camera_frame.empty()) {
    auto camera = kinematics::KinematicChain::from_urdf_file(robot.urdf_path, robot.chain.base_link(),
                                                              robot.camera_frame, Eigen::Isometry3d::Identity());
    if (!camera) return tl::make_unexpected("camera_frame: " + camera.error());
    impl->camera = std::move(*camera);
  }
  return ArmExecutor(std::move(impl));
}

ArmExecutor::ArmExecutor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ArmExecutor::~ArmExecutor() = default;
ArmExecutor::ArmExecutor(ArmExecutor&&) noexcept = default;
ArmExecutor& ArmExecutor::operator=(ArmExecutor&&) noexcept = default;

TrialResult ArmExecutor::execute(const TabletopScene& scene, const GraspCommand& command) const {
  return impl_->run(internal::world_of(scene), command);
}

TrialResult ArmExecutor::execute(const DomesticScene& scene, const GraspCommand& command) const {
  return impl_->run(internal::world_of(scene), command);
}

const kinematics::RobotDescription& ArmExecutor::robot() const { return impl_->robot; }

Eigen::Isometry3d ArmExecutor::camera_pose(const Eigen::Isometry3d& T_world_base, const Eigen::Vector3d& target) const {
  if (!impl_->camera) throw std::logic_error("ArmExecutor::camera_pose: the robot description names no camera_frame");
  const kinematics::KinematicChain& head = *impl_->camera;
  const auto group = impl_->robot.chain.joint_names();
  // The camera chain's joints: those of the planning group at home, the others (the head) free.
  Eigen::VectorXd q = head.middle();
  std::vector<Eigen::Index> free;
  for (int j = 0; j < head.dof(); ++j) {
    const auto it = std::find(group.begin(), group.end(), head.joints()[static_cast<size_t>(j)].name);
    if (it == group.end()) {
      free.push_back(j);
    } else {
      q[j] = impl_->robot.home[it - group.begin()];
    }
  }
  const Eigen::Vector3d aim = T_world_base.inverse() * target;
  // The error: the optical axis less the unit direction to the target (zero only when it looks there).
  const auto error = [&](const Eigen::VectorXd& x) {
    const Eigen::Isometry3d T = head.forward(x);
    return Eigen::Vector3d(T.linear().col(2) - (aim - T.translation()).normalized());
  };
  // Damped Gauss-Newton on the free joints, numeric Jacobian, clamped into the limits.
  for (int iteration = 0; iteration < 50 && !free.empty(); ++iteration) {
    const Eigen::Vector3d e = error(q);
    if (e.norm() < 1e-6) break;
    Eigen::MatrixXd J(3, free.size());
    for (size_t k = 0; k < free.size(); ++k) {
      Eigen::VectorXd dq = q;
      dq[free[k]] += 1e-6;
      J.col(static_cast<Eigen::Index>(k)) = (error(dq) - e) / 1e-6;
    }
    const Eigen::MatrixXd A = J.transpose() * J + 1e-4 * Eigen::MatrixXd::Identity(J.cols(), J.cols());
    const Eigen::VectorXd step = A.ldlt().solve(-J.transpose() * e);
    for (size_t k = 0; k < free.size(); ++k) q[free[k]] += step[static_cast<Eigen::Index>(k)];
    q = head.clamped(q);
  }
  return T_world_base * head.forward(q);
}

ArmExecutor arm_executor(const Config& config) {
  const std::string path =
      config.planner.arm.robot.empty() ? kinematics::default_robot_path() : config.planner.arm.robot;
  auto robot = kinematics::load_robot(path);
  if (!robot) throw ConfigError(robot.error());
  if (robot->camera_frame.empty()) throw ConfigError(path + " names no camera_frame: the robot has no camera");
  auto arm = ArmExecutor::create(*robot, config.gripper);
  if (!arm) throw ConfigError(path + ": " + arm.error());
  return std::move(*arm);
}

RobotStance robot_stance(const ArmExecutor& arm, const Episode& episode, const Episode::View& view,
                         double base_radius, double clearance) {
  RobotStance s;
  s.T_world_base = episode.kind() == "tabletop"
                       ? robot_base_pose(episode.tabletop(), view.T_world_camera, base_radius, clearance)
                       : robot_base_pose(episode.domestic().furniture, view.T_world_camera, base_radius, clearance);
  s.T_world_camera = arm.camera_pose(s.T_world_base, view.target);
  return s;
}

}  // namespace graspd::sim
