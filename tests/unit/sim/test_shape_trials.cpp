// The new procedural shapes in Simbody grasp trials: the elastic-foundation contact accepts their
// meshes, and a finger on a wall, a rim or a bar meets contact samples.
#include <gtest/gtest.h>

#include "graspd/sim/grasp_trial.hpp"

namespace graspd::sim {
namespace {

/// The table of make_tabletop_scene with one object standing at the workspace centre.
TabletopScene scene_with(const std::string& name, const TriangleMesh& mesh) {
  TabletopScene scene = make_tabletop_scene(0, 1);
  SceneObject o;
  o.shape = name;
  o.mesh = mesh;
  o.T_world_object.translation() =
      Eigen::Vector3f(static_cast<float>(scene.workspace_centre.x()), static_cast<float>(scene.workspace_centre.y()),
                      static_cast<float>(scene.table_height) - mesh.bounds().min().z());
  o.id = 2;
  scene.objects.push_back(o);
  return scene;
}

/// A top-down grasp closing along x_world at `p_object` (object frame, no rotation).
Eigen::Isometry3d top_down(const TabletopScene& scene, const Eigen::Vector3d& x_world,
                           const Eigen::Vector3d& p_object) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x_world;
  T.linear().col(2) = -Eigen::Vector3d::UnitZ();
  T.linear().col(1) = T.linear().col(2).cross(x_world);
  T.translation() = scene.objects.front().T_world_object.translation().cast<double>() + p_object;
  return T;
}

TEST(ShapeTrials, MugWallBowlRimAndLBarAreLifted) {
  const float radius = 0.035f, height = 0.09f, bowl_radius = 0.06f, wall = 0.006f;
  const Eigen::Vector2f l_size(0.10f, 0.08f);
  const float bar = 0.03f, l_thickness = 0.045f;
  struct Case {
    std::string name;
    TriangleMesh mesh;
    Eigen::Vector3d x_world, p_object;  ///< closing axis, TCP in the object frame
  };
  const std::vector<Case> cases = {
      // across the cup below the rim (the handle is on +x)
      {"mug",
       make_mug(radius, height, 0.005f, 0.008f, 0.022f),
       Eigen::Vector3d::UnitY(),
       {-0.011, 0, 0.5 * height - 0.02}},
      // across the rim's wall on -x
      {"bowl", make_bowl(bowl_radius, 0.058f, wall), Eigen::Vector3d::UnitX(), {-(bowl_radius - 0.5 * wall), 0, 0.019}},
      // across the bar along x, near its end
      {"l_shape",
       make_l_shape(l_size, bar, l_thickness),
       Eigen::Vector3d::UnitY(),
       {0.02, -0.5 * l_size.y() + 0.5 * bar, 0.5 * l_thickness - 0.008}},
  };
  for (const auto& c : cases) {
    const TabletopScene scene = scene_with(c.name, c.mesh);
    const TrialResult r =
        run_grasp_trial(scene, top_down(scene, c.x_world, c.p_object), 0.05, GripperConfig{}, TrialConfig{});
    EXPECT_EQ(r.outcome, TrialOutcome::Success) << c.name << ": " << r.detail;
  }
}

}  // namespace
}  // namespace graspd::sim
