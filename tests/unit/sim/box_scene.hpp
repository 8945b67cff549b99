#pragma once
/// @file
/// The hand-made scene of the grasp-trial tests: the table of make_tabletop_scene with one
/// 5 x 5 x 10 cm box standing upright at the workspace centre (id 2).

#include "graspd/sim/tabletop.hpp"

namespace graspd::sim::testing {

constexpr float kBoxSide = 0.05f, kBoxHeight = 0.10f;

inline TabletopScene one_box_scene() {
  TabletopScene scene = make_tabletop_scene(0, 1);
  SceneObject box;
  box.shape = "box";
  box.mesh = make_box({kBoxSide, kBoxSide, kBoxHeight});
  box.T_world_object.translation() = Eigen::Vector3f(static_cast<float>(scene.workspace_centre.x()),
                                                     static_cast<float>(scene.workspace_centre.y()),
                                                     static_cast<float>(scene.table_height) + 0.5f * kBoxHeight);
  box.id = 2;
  scene.objects.push_back(box);
  return scene;
}

}  // namespace graspd::sim::testing
