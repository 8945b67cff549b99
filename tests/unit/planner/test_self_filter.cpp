#include <cmath>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "graspd/planner/arm_collision.hpp"
#include "graspd/planner/arm_planner.hpp"
#include "graspd/planner/arm_robot.hpp"
#include "graspd/planner/scene.hpp"
#include "graspd/planner/self_filter.hpp"

namespace graspd::planner {
namespace {

/// Points every 5 mm on the surface of a link shape posed at T (base frame).
void sample_surface(const kinematics::LinkShape& s, const Eigen::Isometry3d& T, std::vector<Eigen::Vector3f>& out) {
  constexpr double kStep = 0.005;
  const auto add = [&](const Eigen::Vector3d& local) { out.push_back((T * local).cast<float>()); };
  switch (s.kind) {
    case kinematics::LinkShape::Kind::Box: {
      const Eigen::Vector3d h = 0.5 * s.size;
      for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (double a = -h[u]; a <= h[u]; a += kStep) {
          for (double b = -h[v]; b <= h[v]; b += kStep) {
            for (double side : {-1.0, 1.0}) {
              Eigen::Vector3d p;
              p[axis] = side * h[axis];
              p[u] = a;
              p[v] = b;
              add(p);
            }
          }
        }
      }
      break;
    }
    case kinematics::LinkShape::Kind::Cylinder: {
      const double r = s.size.x(), half = 0.5 * s.size.y();
      const double dphi = kStep / r;
      for (double phi = 0; phi < 2 * M_PI; phi += dphi) {
        for (double z = -half; z <= half; z += kStep) add({r * std::cos(phi), r * std::sin(phi), z});
        for (double rho = 0; rho <= r; rho += kStep) {
          add({rho * std::cos(phi), rho * std::sin(phi), half});
          add({rho * std::cos(phi), rho * std::sin(phi), -half});
        }
      }
      break;
    }
    case kinematics::LinkShape::Kind::Sphere: {
      const double r = s.size.x();
      for (double theta = 0; theta <= M_PI; theta += kStep / r) {
        for (double phi = 0; phi < 2 * M_PI; phi += kStep / r) {
          add({r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi), r * std::cos(theta)});
        }
      }
      break;
    }
  }
}

/// The table's top, 0.45-1.0 m ahead of the robot at 0.705 m.
std::vector<Eigen::Vector3f> table_top() {
  std::vector<Eigen::Vector3f> out;
  for (double x = 0.455; x < 1.0; x += 0.01) {
    for (double y = -0.445; y < 0.45; y += 0.01) out.emplace_back(x, y, 0.705);
  }
  return out;
}

octomap::OcTree occupied_only(const std::vector<Eigen::Vector3f>& points) {
  octomap::OcTree map(0.01);
  for (const auto& p : points) map.updateNode(octomap::point3d(p.x(), p.y(), p.z()), true);
  return map;
}

size_t occupied_voxels(const octomap::OcTree& map) { return occupied_centres(map).size(); }

Eigen::Isometry3d camera_at(const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p;
  return T;
}

// The arm reaches over the table into the head camera's view, where its surface is in the frame's
// depth. Cut out by the self filter it is no obstacle to itself, and in a kept map the space it
// stands in is seen; the table stays as it was. Without the filter the same frame makes the arm's
// own posture touch "the map".
TEST(SelfFilter, TheArmInViewIsNotInTheMapAndIsNoObstacleToItself) {
  const ArmRobot arm = load_arm_robot("");
  // A posture over the table: the pre-grasp of a top grasp there, planned in a map of the table.
  const octomap::OcTree table = occupied_only(table_top());
  GraspProposal grasp;
  grasp.T_base_grasp.linear().col(0) = Eigen::Vector3d::UnitY();
  grasp.T_base_grasp.linear().col(1) = Eigen::Vector3d::UnitX();
  grasp.T_base_grasp.linear().col(2) = -Eigen::Vector3d::UnitZ();
  grasp.T_base_grasp.translation() = Eigen::Vector3d(0.625, 0.0, 0.78);
  grasp.width = 0.06;
  ArmPlannerOptions options;
  options.time_budget_s = 3.0;
  ArmPlanner planner(arm.robot, GripperConfig{}, options);
  const ArmCollisionWorld table_world(arm.geometry, arm.allowed, table, 0.002);
  const ArmPlan reach = planner.plan(table_world, arm.robot.home, grasp);
  ASSERT_TRUE(reach.planned()) << reach.reason;
  const Eigen::VectorXd q = reach.to_pregrasp.points.back().position;

  // The frame: the table and every link's surface at q.
  std::vector<Eigen::Vector3f> points = table_top();
  const std::vector<Eigen::Isometry3d> links = arm.geometry.link_poses(q);
  for (size_t i = 0; i < links.size(); ++i) {
    const Eigen::Vector3d origin = links[i].translation();
    if (origin.x() < 0.3 || origin.z() < 0.75) continue;  // the arm's part out over the table
    for (const auto& s : arm.geometry.shapes(i)) sample_surface(s, links[i] * s.T_link_shape, points);
  }
  ASSERT_GT(points.size(), table_top().size() + 1000) << "the posture puts no link over the table";
  const octomap::OcTree frame = occupied_only(points);
  const Eigen::Isometry3d head = camera_at({0.15, 0.0, 1.25});

  // Without a robot to cut out, the arm is an obstacle to itself.
  PerceptionConfig frame_mode;
  {
    octomap::OcTree raw(frame);
    Scene blind(frame_mode, SceneConfig{});
    const SceneUse use = blind.update("", raw, head, 1.0, &q);
    EXPECT_FALSE(use.self_filtered);
    const ArmCollisionWorld world(arm.geometry, arm.allowed, *use.map, 0.002);
    const auto contact = world.collision(q);
    ASSERT_TRUE(contact) << "the test's frame must put the arm's surface in the map";
    EXPECT_EQ(contact->other, "the map");
  }

  // Cut out in the frame's own map (perception.map frame).
  const SelfFilter filter(arm.geometry, 0.03);
  const SelfFilter::Posed posed = filter.pose(q);
  {
    octomap::OcTree cut(frame);
    Scene scene(frame_mode, SceneConfig{}, &arm);
    const SceneUse use = scene.update("", cut, head, 1.0, &q);
    EXPECT_TRUE(use.self_filtered);
    EXPECT_GT(use.self_voxels, 100u);
    const ArmCollisionWorld world(arm.geometry, arm.allowed, *use.map, 0.002);
    EXPECT_FALSE(world.collision(q)) << "the arm in view is no obstacle to itself";
    EXPECT_EQ(occupied_voxels(cut), occupied_voxels(table)) << "the table is all there, and nothing of the arm";
    for (const Eigen::Vector3f& c : occupied_centres(cut)) {
      ASSERT_FALSE(filter.on_robot(posed, c.cast<double>())) << "a voxel of the arm is left at " << c.transpose();
    }
    // Planned from elsewhere (the home posture), the arm's old place is an obstacle again.
    octomap::OcTree homed(frame);
    const SceneUse at_home = scene.update("", homed, head, 1.0, nullptr);
    EXPECT_LT(at_home.self_voxels, use.self_voxels / 10) << "the filter cuts the robot where it is said to be";
  }

  // In a kept map the arm's voxels are seen, not occupied.
  PerceptionConfig kept_mode;
  kept_mode.map = "kept";
  octomap::OcTree cut(frame);
  Scene kept(kept_mode, SceneConfig{}, &arm);
  const SceneUse use = kept.update("head", cut, head, 1.0, &q);
  ASSERT_TRUE(use.kept) << use.note;
  const SceneMap& map = *kept.map("head");
  size_t seen_on_arm = 0;
  for (size_t k = table_top().size(); k < points.size(); ++k) {
    const Knowledge at = map.at(points[k].cast<double>());
    ASSERT_NE(at, Knowledge::Occupied) << "the arm's surface at " << points[k].transpose() << " is in the map";
    seen_on_arm += at == Knowledge::Free;
  }
  EXPECT_EQ(seen_on_arm, points.size() - table_top().size()) << "where the arm is, nothing else can be";
  for (const Eigen::Vector3f& p : table_top()) ASSERT_EQ(map.at(p.cast<double>()), Knowledge::Occupied);
}

}  // namespace
}  // namespace graspd::planner
