#include "graspd/sim/tabletop.hpp"

#include <cmath>

namespace graspd::sim {

RayCastScene TabletopScene::ray_cast_scene() const {
  RayCastScene scene;
  scene.add(table, T_world_table, 1);
  for (const auto& o : objects) scene.add(o.mesh, o.T_world_object, o.id);
  scene.commit();
  return scene;
}

SceneObject random_object(std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const auto range = [&](float lo, float hi) { return lo + (hi - lo) * u01(rng); };
  SceneObject o;
  switch (std::uniform_int_distribution<int>(0, 4)(rng)) {
    case 0:
      o.shape = "box";
      o.mesh = make_box({range(0.03f, 0.07f), range(0.03f, 0.10f), range(0.04f, 0.14f)});
      break;
    case 1:
      o.shape = "cylinder";
      o.mesh = make_cylinder(range(0.02f, 0.035f), range(0.05f, 0.14f));
      break;
    case 2:
      o.shape = "ellipsoid";
      o.mesh = make_ellipsoid({range(0.02f, 0.035f), range(0.02f, 0.035f), range(0.02f, 0.05f)});
      break;
    case 3:
      o.shape = "capsule";
      o.mesh = make_capsule(range(0.015f, 0.03f), range(0.02f, 0.08f));
      break;
    default:
      o.shape = "superquadric";
      o.mesh = make_superquadric({range(0.02f, 0.035f), range(0.02f, 0.035f), range(0.025f, 0.06f)}, range(0.3f, 1.2f),
                                 range(0.3f, 1.2f));
      break;
  }
  return o;
}

TabletopScene make_tabletop_scene(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  TabletopScene scene;
  const Eigen::Vector3f table_size(1.0f, 0.8f, 0.04f);
  scene.table = make_box(table_size);
  scene.T_world_table.translation() = Eigen::Vector3f(static_cast<float>(scene.workspace_centre.x()), 0.0f,
                                                      static_cast<float>(scene.table_height) - 0.5f * table_size.z());
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const float half_ws = static_cast<float>(scene.workspace_size / 2);
  std::vector<std::pair<Eigen::Vector2f, float>> footprints;  // centre, radius
  for (int i = 0; i < n; ++i) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      SceneObject o = random_object(rng);
      const Eigen::AlignedBox3f b = o.mesh.bounds();
      const float radius = 0.5f * b.sizes().head<2>().norm();
      const Eigen::Vector2f centre(static_cast<float>(scene.workspace_centre.x()) + (2 * u01(rng) - 1) * half_ws,
                                   static_cast<float>(scene.workspace_centre.y()) + (2 * u01(rng) - 1) * half_ws);
      bool overlaps = false;
      for (const auto& [c, r] : footprints) overlaps |= (c - centre).norm() < r + radius + 0.01f;
      if (overlaps) continue;
      const float yaw = 2 * static_cast<float>(M_PI) * u01(rng);
      o.T_world_object = Eigen::Isometry3f::Identity();
      o.T_world_object.linear() = Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()).toRotationMatrix();
      o.T_world_object.translation() =
          Eigen::Vector3f(centre.x(), centre.y(), static_cast<float>(scene.table_height) - b.min().z());
      o.id = static_cast<uint16_t>(2 + scene.objects.size());
      footprints.emplace_back(centre, radius);
      scene.objects.push_back(std::move(o));
      break;
    }
  }
  return scene;
}

Eigen::Isometry3d camera_on_sphere(const Eigen::Vector3d& target, double d, double phi, double theta) {
  const Eigen::Vector3d position =
      target + d * Eigen::Vector3d(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta), std::cos(phi));
  const Eigen::Vector3d z = (target - position).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

PinholeCamera thesis_camera() {
  PinholeCamera c;
  c.width = 640;
  c.height = 480;
  c.fx = 620.3;
  c.fy = 620.7;
  c.cx = 331.3;
  c.cy = 235.2;
  return c;
}

}  // namespace graspd::sim
