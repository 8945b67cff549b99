#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "graspd/common/fingerprint.hpp"
#include "graspd/kinematics/ik.hpp"
#include "graspd/kinematics/robot.hpp"
#include "graspd/kinematics/robot_geometry.hpp"
#include "graspd/kinematics/trajectory.hpp"
#include "graspd/testing/scratch_dir.hpp"

namespace graspd::kinematics {
namespace {

const std::string kRobot = default_robot_path();

/// Two links of 0.4 and 0.3 m turning about z, then a slider along the last link's x; the first
/// joint turns 0..0.5 rad only.
const char* kPlanarArm = R"(<?xml version="1.0"?>
<robot name="planar">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="0" upper="0.5" velocity="1" effort="1"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.1" velocity="0.1" effort="10"/></joint>
  <joint name="fixed_tip" type="fixed"><parent link="l3"/><child link="tip"/><origin xyz="0.05 0 0"/></joint>
</robot>)";

KinematicChain planar_arm() {
  auto chain = KinematicChain::from_urdf_string(kPlanarArm, "base", "tip", Eigen::Isometry3d::Identity());
  EXPECT_TRUE(chain) << chain.error();
  return *chain;
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) q[i++] = x;
  return q;
}

TEST(KinematicChain, ForwardKinematicsOfAPlanarArmIsItsGeometry) {
  const KinematicChain chain = planar_arm();
  ASSERT_EQ(chain.dof(), 3);
  EXPECT_EQ(chain.joint_names(), (std::vector<std::string>{"j1", "j2", "j3"}));
  EXPECT_TRUE(chain.forward(vec({0, 0, 0})).translation().isApprox(Eigen::Vector3d(0.75, 0, 0.1)));
  // The elbow at 90 degrees: the second link and the tip point along y.
  EXPECT_TRUE(chain.forward(vec({0, M_PI / 2, 0.1})).translation().isApprox(Eigen::Vector3d(0.4, 0.45, 0.1)));
  const Eigen::Isometry3d T = chain.forward(vec({0.5, 0, 0}));
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(0.75 * std::cos(0.5), 0.75 * std::sin(0.5), 0.1)));
  EXPECT_NEAR(Eigen::AngleAxisd(T.linear()).angle(), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(chain.joints()[2].upper, 0.1);
  EXPECT_TRUE(std::isinf(chain.joints()[1].upper));
  // 0.4 + 0.3 + 0.05 of offsets and 0.1 of slider: the reach bound from the first joint.
  EXPECT_NEAR(chain.reach(), 0.85, 1e-12);
}

TEST(KinematicChain, JacobianIsTheDerivativeOfForwardKinematics) {
  const auto robot = load_robot(kRobot);
  ASSERT_TRUE(robot) << robot.error();
  std::mt19937_64 sampler(1);
  for (int n = 0; n < 20; ++n) {
    const Eigen::VectorXd q = random_configuration(robot->chain, sampler);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J;
    const Eigen::Isometry3d T = robot->chain.forward(q, J);
    EXPECT_TRUE(T.isApprox(robot->chain.forward(q), 1e-12));
    for (int i = 0; i < robot->chain.dof(); ++i) {
      const double h = 1e-6;
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(q.size());
      dq[i] = h;
      const Eigen::Matrix<double, 6, 1> numeric = pose_error(robot->chain.forward(q + dq), T) / h;
      EXPECT_LE((numeric - J.col(i)).norm(), 1e-5) << "joint " << i;
    }
  }
}

TEST(Robot, TheShippedRobotIsTiagoLike) {
  const auto robot = load_robot(kRobot);
  ASSERT_TRUE(robot) << robot.error();
  const KinematicChain& chain = robot->chain;
  ASSERT_EQ(chain.dof(), 8);  // the torso lift and seven arm joints
  EXPECT_EQ(chain.joints()[0].name, "torso_lift_joint");
  EXPECT_EQ(chain.joints()[0].type, Joint::Type::Prismatic);
  EXPECT_DOUBLE_EQ(chain.joints()[0].upper, 0.35);
  EXPECT_NEAR(chain.joints()[1].upper, 157.5 * M_PI / 180, 1e-6);  // arm_1
  EXPECT_NEAR(chain.joints()[3].lower, -202.5 * M_PI / 180, 1e-6);  // arm_3
  EXPECT_NEAR(chain.joints()[6].upper, 81.0 * M_PI / 180, 1e-6);    // arm_6
  EXPECT_TRUE(chain.within_limits(robot->home));
  // The grasp frame at home: the tucked arm holds the gripper beside the torso, above the base.
  const Eigen::Isometry3d T = chain.forward(robot->home);
  EXPECT_GT(T.translation().z(), 0.5);
  EXPECT_LT(T.translation().head<2>().norm(), 0.6);
  // The arm reaches about 0.8 m from the shoulder; the bound adds the torso's travel and offsets.
  EXPECT_GT(chain.reach(), 0.8);
  EXPECT_LT(chain.reach(), 2.0);
  EXPECT_EQ(robot->camera_frame, "head_camera_optical_frame");
}

TEST(Ik, RoundTripsRandomConfigurationsOfTheShippedRobot) {
  const auto robot = load_robot(kRobot);
  ASSERT_TRUE(robot) << robot.error();
  IkOptions options;
  options.time_budget_s = 0.05;  // generous: the benchmark measures the 5 ms budget, the test the solver
  IkSolver ik(robot->chain, options, 7);
  std::mt19937_64 sampler(8);
  int solved = 0;
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    const Eigen::Isometry3d target = robot->chain.forward(random_configuration(robot->chain, sampler));
    const IkResult r = ik.solve(target, robot->chain.middle());
    if (!r.solved()) {
      ADD_FAILURE() << "pose " << k << ": " << r.reason;
      continue;
    }
    ++solved;
    EXPECT_TRUE(robot->chain.within_limits(r.q));
    const Eigen::Matrix<double, 6, 1> e = pose_error(target, robot->chain.forward(r.q));
    EXPECT_LE(e.head<3>().norm(), options.position_tolerance);
    EXPECT_LE(e.tail<3>().norm(), options.orientation_tolerance);
  }
  EXPECT_GE(solved, n - 2);
}

TEST(Ik, APoseOutOfReachIsReportedNotApproximated) {
  const auto robot = load_robot(kRobot);
  ASSERT_TRUE(robot) << robot.error();
  IkSolver ik(robot->chain);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0.0, 0.8);
  const IkResult r = ik.solve(far, robot->home);
  EXPECT_EQ(r.status, IkResult::Status::OutOfReach);
  EXPECT_NE(r.reason.find("reaches"), std::string::npos) << r.reason;
  EXPECT_GT(r.position_error, 1.0);

  // Within the reach radius but past a joint limit: the planar arm's shoulder turns 0..0.5 rad
  // only, so the point at 2 rad is no joint positions' TCP; the best try is reported, not taken.
  IkSolver planar(planar_arm());
  Eigen::Isometry3d behind = Eigen::Isometry3d::Identity();
  behind.translation() = Eigen::Vector3d(0.7 * std::cos(2.0), 0.7 * std::sin(2.0), 0.1);
  behind.linear() = Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const IkResult p = planar.solve(behind, planar.chain().middle());
  EXPECT_EQ(p.status, IkResult::Status::NoSolution);
  EXPECT_FALSE(p.solved());
  EXPECT_GT(p.position_error, 0.01);
  EXPECT_GT(p.attempts, 1);
  EXPECT_NE(p.reason.find("no joint positions"), std::string::npos) << p.reason;
  EXPECT_TRUE(planar.chain().within_limits(p.q));
}

TEST(Robot, BadDescriptionsAreRefusedWithTheReason) {
  const auto dir = testing::scratch_dir();
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  write("planar.urdf", kPlanarArm);
  const auto expect_refused = [&](const std::string& yaml, const std::string& words) {
    const auto robot = load_robot(write("robot.yaml", yaml));
    ASSERT_FALSE(robot) << yaml;
    EXPECT_NE(robot.error().find(words), std::string::npos) << robot.error();
  };
  EXPECT_NE(load_robot((dir / "none.yaml").string()).error().find("no such file"), std::string::npos);
  expect_refused("planning_group: {base_link: base, tip_link: tip}\n", "'urdf'");
  expect_refused("urdf: missing.urdf\nplanning_group: {base_link: base, tip_link: tip}\n", "missing.urdf");
  expect_refused("urdf: planar.urdf\nplanning_group: {base_link: base, tip_link: hand}\n", "no link 'hand'");
  expect_refused("urdf: planar.urdf\nplanning_group: {base_link: tip, tip_link: base}\n", "is not below");
  expect_refused("urdf: planar.urdf\nplanning_group: {base_link: base, tip_link: tip}\nhome: {j1: 0.1, j2: 0}\n",
                 "no position for j3");
  expect_refused("urdf: planar.urdf\nplanning_group: {base_link: base, tip_link: tip}\n"
                 "home: {j1: 0.1, j2: 0, j3: 0, j9: 1}\n",
                 "j9");
  expect_refused("urdf: planar.urdf\nplanning_group: {base_link: base, tip_link: tip}\nhome: {j1: 1.0, j2: 0, j3: 0}\n",
                 "limits");
  expect_refused("urdf: planar.urdf\nplanning_group: {base_link: base, tip_link: tip}\ncamera_frame: eye\n",
                 "'camera_frame'");
  const auto ok = load_robot(write("robot.yaml", "urdf: planar.urdf\nplanning_group: {base_link: base, tip_link: tip, "
                                                  "tcp: {xyz: [0.1, 0, 0]}}\n"));
  ASSERT_TRUE(ok) << ok.error();
  EXPECT_TRUE(ok->chain.forward(vec({0, 0, 0})).translation().isApprox(Eigen::Vector3d(0.85, 0, 0.1)));
}

TEST(RobotGeometry, TheShippedRobotsAllowedCollisionsAreStableAndCached) {
  const auto robot = load_robot(kRobot);
  ASSERT_TRUE(robot) << robot.error();
  const auto geometry = RobotGeometry::load(*robot);
  ASSERT_TRUE(geometry) << geometry.error();
  EXPECT_EQ(geometry->links().size(), 15u);  // the fingers included
  const AllowedCollisions first = geometry->compute_allowed_collisions(10000, 1);
  const AllowedCollisions second = geometry->compute_allowed_collisions(10000, 2);
  for (const auto& [pair, reason] : first.pairs) {
    const auto it = second.pairs.find(pair);
    EXPECT_TRUE(it != second.pairs.end() && it->second == reason) << pair.first << " " << pair.second;
  }
  for (const auto& [pair, reason] : second.pairs) {
    EXPECT_TRUE(first.pairs.count(pair)) << pair.first << " " << pair.second << " only with seed 2 (" << to_string(reason) << ")";
  }
  // Neighbours through a link without shapes (the flange) are adjacent; the arm can hit the torso.
  EXPECT_EQ(first.pairs.at({"arm_7_link", "gripper_link"}), AllowedReason::Adjacent);
  EXPECT_EQ(first.pairs.at({"base_link", "torso_fixed_link"}), AllowedReason::Adjacent);
  EXPECT_FALSE(first.allowed("gripper_link", "torso_fixed_link"));
  EXPECT_FALSE(first.allowed("arm_5_link", "base_link"));
  for (const auto& [pair, reason] : first.pairs) EXPECT_NE(reason, AllowedReason::Default) << pair.first;

  // The matrix in the repository is the one of today's URDF, and what the cache reader returns.
  std::ifstream committed(robot->allowed_collisions_path);
  const std::string text((std::istreambuf_iterator<char>(committed)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(file_fingerprint(robot->urdf_path).value_or("?")), std::string::npos)
      << "run graspd-robot to refresh " << robot->allowed_collisions_path;
  const std::string copy = (testing::scratch_dir() / "committed.acm.yaml").string();
  std::ofstream(copy) << text;  // read a copy: a stale cache is rewritten, never in the source tree
  const auto cached = cached_allowed_collisions(*geometry, *robot, copy, 20);
  ASSERT_TRUE(cached) << cached.error();
  EXPECT_EQ(cached->samples, 10000);
  EXPECT_EQ(cached->pairs, first.pairs);

  // A missing cache is computed and written; one of another URDF is computed again.
  const std::string scratch = (testing::scratch_dir() / "robot.acm.yaml").string();
  const auto made = cached_allowed_collisions(*geometry, *robot, scratch, 500);
  ASSERT_TRUE(made);
  EXPECT_EQ(made->samples, 500);
  const auto read = cached_allowed_collisions(*geometry, *robot, scratch, 20);
  ASSERT_TRUE(read);
  EXPECT_EQ(read->samples, 500);  // read, not sampled again
  EXPECT_EQ(read->pairs, made->pairs);
  std::ofstream(scratch) << "urdf_fingerprint: \"0000000000000000\"\nsamples: 3\npairs: []\n";
  EXPECT_EQ(cached_allowed_collisions(*geometry, *robot, scratch, 20)->samples, 20);
  std::ofstream(scratch) << "urdf_fingerprint: [unclosed\n";
  EXPECT_FALSE(cached_allowed_collisions(*geometry, *robot, scratch, 20));
  // A reason the reader does not know is an error, not a pair silently left unchecked.
  std::string bad = text;  // the committed cache, valid for this URDF and method
  bad.replace(bad.find(", adjacent]"), 11, ", sometimes]");
  std::ofstream(scratch) << bad;
  const auto unknown = cached_allowed_collisions(*geometry, *robot, scratch, 20);
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().find("sometimes"), std::string::npos) << unknown.error();
}

TEST(RobotGeometry, SelfCollisionIsFoundWhereLinksTouchAndNotAtHome) {
  const auto robot = load_robot(kRobot);
  ASSERT_TRUE(robot) << robot.error();
  const auto geometry = RobotGeometry::load(*robot);
  ASSERT_TRUE(geometry) << geometry.error();
  const AllowedCollisions allowed = geometry->compute_allowed_collisions(2000, 1);
  EXPECT_FALSE(geometry->self_collision(robot->home, allowed));
  std::mt19937_64 rng(5);
  int colliding = 0, free = 0;
  for (int k = 0; k < 500; ++k) {
    const Eigen::VectorXd q = random_configuration(robot->chain, rng);
    const auto hit = geometry->self_collision(q, allowed);
    if (!hit) {
      ++free;
      continue;
    }
    ++colliding;
    const auto& links = geometry->links();
    const auto a = static_cast<size_t>(std::find(links.begin(), links.end(), hit->first) - links.begin());
    const auto b = static_cast<size_t>(std::find(links.begin(), links.end(), hit->second) - links.begin());
    EXPECT_TRUE(geometry->links_collide(a, b, geometry->link_poses(q)));
    EXPECT_FALSE(allowed.allowed(hit->first, hit->second));
  }
  EXPECT_GT(colliding, 0);  // uniform samples often put the arm into the torso
  EXPECT_GT(free, 0);
  // The link poses are the chain's: the gripper link sits where FK puts the tip.
  const auto& links = geometry->links();
  const auto gripper = static_cast<size_t>(std::find(links.begin(), links.end(), "gripper_link") - links.begin());
  const Eigen::VectorXd q = random_configuration(robot->chain, rng);
  EXPECT_TRUE((geometry->link_poses(q)[gripper] * robot->T_tip_tcp).isApprox(robot->chain.forward(q), 1e-9));
}

TEST(RobotGeometry, MeshCollisionShapesAreRefusedWithTheReason) {
  const auto dir = testing::scratch_dir();
  std::ofstream(dir / "mesh.urdf") << R"(<robot name="m"><link name="base"/>
    <link name="l1"><collision><geometry><mesh filename="arm.stl"/></geometry></collision></link>
    <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>)";
  std::ofstream(dir / "mesh.yaml") << "urdf: mesh.urdf\nplanning_group: {base_link: base, tip_link: l1}\n";
  const auto robot = load_robot((dir / "mesh.yaml").string());
  ASSERT_TRUE(robot) << robot.error();
  const auto geometry = RobotGeometry::load(*robot);
  ASSERT_FALSE(geometry);
  EXPECT_NE(geometry.error().find("mesh"), std::string::npos) << geometry.error();
}

/// Points spread over a shape grown by margin (its corners, edges and inside), in its link's frame.
std::vector<Eigen::Vector3d> points_of(const LinkShape& s, double margin, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < 400; ++k) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if (k < 8) p = Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);  // the corners
    switch (s.kind) {
      case LinkShape::Kind::Box: p = p.cwiseProduct(0.5 * s.size + Eigen::Vector3d::Constant(margin)); break;
      case LinkShape::Kind::Cylinder: {
        const double r = s.size.x() + margin;
        Eigen::Vector2d xy = p.head<2>();
        if (xy.norm() > 1) xy.normalize();
        p = Eigen::Vector3d(r * xy.x(), r * xy.y(), p.z() * (0.5 * s.size.y() + margin));
        break;
      }
      case LinkShape::Kind::Sphere: p = (s.size.x() + margin) * (p.norm() > 1 ? p.normalized() : p); break;
    }
    out.push_back(s.T_link_shape * p);
  }
  return out;
}

TEST(RobotGeometry, CoveringSpheresHoldEveryShapeOfTheShippedRobot) {
  const auto robot = load_robot(kRobot);
  ASSERT_TRUE(robot) << robot.error();
  const auto geometry = RobotGeometry::load(*robot);
  ASSERT_TRUE(geometry) << geometry.error();
  std::mt19937_64 rng(5);
  int shapes = 0;
  for (size_t i = 0; i < geometry->links().size(); ++i) {
    for (const LinkShape& s : geometry->shapes(i)) {
      ++shapes;
      const auto spheres = covering_spheres(s, 0.01);
      ASSERT_FALSE(spheres.empty());
      EXPECT_LE(spheres.size(), 64u) << geometry->links()[i];
      for (const Eigen::Vector3d& p : points_of(s, 0.01, rng)) {
        const bool held = std::any_of(spheres.begin(), spheres.end(), [&](const Sphere& b) {
          return (p - b.centre).norm() <= b.radius + 1e-9;
        });
        ASSERT_TRUE(held) << geometry->links()[i] << ": " << p.transpose() << " is in no sphere";
        EXPECT_LE((p - s.T_link_shape.translation()).norm(), bounding_radius(s, 0.01) + 1e-9);
      }
    }
  }
  EXPECT_GE(shapes, 17);  // the fingers are shapes too
}

TEST(RobotGeometry, NoPointMovesFartherThanTheSpeedBoundsAllow) {
  const auto robot = load_robot(kRobot);
  ASSERT_TRUE(robot) << robot.error();
  const auto geometry = RobotGeometry::load(*robot);
  ASSERT_TRUE(geometry) << geometry.error();
  const int dof = robot->chain.dof();
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> small(-0.05, 0.05);
  double tightest = 0;  // the largest displacement seen over its bound
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::VectorXd q = random_configuration(robot->chain, rng);
    Eigen::VectorXd dq(dof);
    for (int j = 0; j < dof; ++j) dq[j] = small(rng);
    const Eigen::VectorXd q2 = robot->chain.clamped(q + dq);
    const auto before = geometry->link_poses(q), after = geometry->link_poses(q2);
    for (size_t i = 0; i < geometry->links().size(); ++i) {
      double bound = 0;
      for (int j = 0; j < dof; ++j) bound += geometry->speed_bound(i, j) * std::abs(q2[j] - q[j]);
      for (const LinkShape& s : geometry->shapes(i)) {
        for (const Eigen::Vector3d& p : points_of(s, 0, rng)) {
          const double moved = (after[i] * p - before[i] * p).norm();
          ASSERT_LE(moved, bound + 1e-12) << geometry->links()[i] << " at trial " << trial;
          if (bound > 0) tightest = std::max(tightest, moved / bound);
        }
      }
    }
  }
  EXPECT_GT(tightest, 0.3) << "the bounds hold but are far looser than they need be";
  // The base does not move with the arm; the head moves with the torso lift only.
  const auto& links = geometry->links();
  const auto index = [&](const std::string& name) {
    return static_cast<size_t>(std::find(links.begin(), links.end(), name) - links.begin());
  };
  for (int j = 0; j < dof; ++j) EXPECT_EQ(geometry->speed_bound(index("base_link"), j), 0);
  EXPECT_EQ(geometry->speed_bound(index("head_2_link"), 0), 1);
  for (int j = 1; j < dof; ++j) EXPECT_EQ(geometry->speed_bound(index("head_2_link"), j), 0);
}

TEST(Trajectory, TimedPathsKeepToTheWaypointsAndTheLimits) {
  const KinematicChain chain = planar_arm();
  const Eigen::VectorXd a_max = vec({2.0, 1.0, 0.5});
  const std::vector<Eigen::VectorXd> path{vec({0, 0, 0}), vec({0.5, 1.0, 0.0}), vec({0.5, 1.0, 0.1}),
                                          vec({0.2, -0.5, 0.05})};
  for (Timing timing : {Timing::StopAtWaypoints, Timing::Continuous}) {
    const JointTrajectory t = time_parameterise(chain, a_max, path, timing, 0.02);
    ASSERT_GE(t.points.size(), path.size());
    EXPECT_EQ(t.joint_names, chain.joint_names());
    EXPECT_TRUE(t.points.front().position.isApprox(path.front()));
    EXPECT_TRUE(t.points.back().position.isApprox(path.back()));
    EXPECT_EQ(t.points.front().velocity.norm(), 0);
    EXPECT_EQ(t.points.back().velocity.norm(), 0);
    for (const Eigen::VectorXd& w : path) {  // every waypoint is passed through
      bool passed = false;
      for (const auto& p : t.points) passed = passed || (p.position - w).norm() < 1e-9;
      EXPECT_TRUE(passed) << w.transpose();
    }
    for (size_t k = 0; k + 1 < t.points.size(); ++k) {
      const auto& p = t.points[k];
      const auto& n = t.points[k + 1];
      ASSERT_GT(n.time, p.time);
      for (int j = 0; j < chain.dof(); ++j) {
        const double v_max = chain.joints()[static_cast<size_t>(j)].max_velocity;
        const double limit = v_max > 0 ? v_max : 1.0;
        EXPECT_LE(std::abs(p.velocity[j]), limit + 1e-9) << "joint " << j;
        // Between two points the motion is on one straight segment: the mean velocity between them
        // cannot exceed the limit either.
        EXPECT_LE(std::abs(n.position[j] - p.position[j]) / (n.time - p.time), limit + 1e-6);
        if (timing == Timing::StopAtWaypoints) {
          EXPECT_LE(std::abs(n.velocity[j] - p.velocity[j]) / (n.time - p.time), a_max[j] + 1e-6) << "joint " << j;
        }
      }
    }
    EXPECT_TRUE(t.position_at(-1).isApprox(path.front()));
    EXPECT_TRUE(t.position_at(1e9).isApprox(path.back()));
  }
  // One waypoint: a trajectory that stays there.
  const JointTrajectory still = time_parameterise(chain, a_max, {vec({0.1, 0.2, 0.0})}, Timing::Continuous);
  ASSERT_EQ(still.points.size(), 1u);
  EXPECT_EQ(still.duration(), 0);
}

}  // namespace
}  // namespace graspd::kinematics
