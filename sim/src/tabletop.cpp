#include "graspd/sim/tabletop.hpp"

#include <algorithm>
#include <cmath>

#include "graspd/sim/objects.hpp"

namespace graspd::sim {

RayCastScene TabletopScene::ray_cast_scene() const {
  RayCastScene scene;
  scene.add(table, T_world_table, 1);
  for (const auto& o : objects) scene.add(o.mesh, o.T_world_object, o.id);
  scene.commit();
  return scene;
}

SceneObject random_object(std::mt19937_64& rng) { return ObjectCatalog::procedural().draw(rng); }

std::vector<SceneObject> place_objects(const SupportSurface& surface, int n, uint16_t first_id, std::mt19937_64& rng,
                                       std::vector<std::pair<Eigen::Vector2f, float>>& occupied,
                                       const ObjectCatalog* catalog) {
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const Eigen::Rotation2Df yaw_surface(static_cast<float>(surface.yaw));
  std::vector<SceneObject> placed;
  for (int i = 0; i < n; ++i) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      SceneObject o = catalog != nullptr ? catalog->draw(rng) : random_object(rng);
      const Eigen::AlignedBox3f b = o.mesh.bounds();
      if (b.sizes().z() > surface.clearance - 0.02) continue;
      const float radius = 0.5f * b.sizes().head<2>().norm();
      const Eigen::Vector2f local((u01(rng) - 0.5f) * static_cast<float>(surface.size.x()),
                                  (u01(rng) - 0.5f) * static_cast<float>(surface.size.y()));
      const Eigen::Vector2f centre = surface.centre.head<2>().cast<float>() + yaw_surface * local;
      bool overlaps = false;
      for (const auto& [c, r] : occupied) overlaps |= (c - centre).norm() < r + radius + 0.01f;
      if (overlaps) continue;
      o.T_world_object = Eigen::Isometry3f::Identity();
      o.T_world_object.linear() =
          Eigen::AngleAxisf(2 * static_cast<float>(M_PI) * u01(rng), Eigen::Vector3f::UnitZ()).toRotationMatrix();
      o.T_world_object.translation() =
          Eigen::Vector3f(centre.x(), centre.y(), static_cast<float>(surface.centre.z()) - b.min().z());
      o.id = static_cast<uint16_t>(first_id + placed.size());
      occupied.emplace_back(centre, radius);
      placed.push_back(std::move(o));
      break;
    }
  }
  return placed;
}

TabletopScene make_tabletop_scene(int n, uint64_t seed, const ObjectCatalog* catalog) {
  std::mt19937_64 rng(seed);
  TabletopScene scene;
  const Eigen::Vector3f table_size(1.0f, 0.8f, 0.04f);
  scene.table = make_box(table_size);
  scene.T_world_table.translation() = Eigen::Vector3f(static_cast<float>(scene.workspace_centre.x()), 0.0f,
                                                      static_cast<float>(scene.table_height) - 0.5f * table_size.z());
  const SupportSurface workspace{scene.workspace_centre, {scene.workspace_size, scene.workspace_size}, 0.0};
  std::vector<std::pair<Eigen::Vector2f, float>> occupied;
  scene.objects = place_objects(workspace, n, 2, rng, occupied, catalog);
  return scene;
}

RayCastScene DomesticScene::ray_cast_scene() const {
  RayCastScene scene;
  for (const auto& part : furniture.parts) scene.add(part, Eigen::Isometry3f::Identity(), 1);
  for (const auto& o : objects) scene.add(o.mesh, o.T_world_object, o.id);
  scene.commit();
  return scene;
}

DomesticScene make_domestic_scene(uint64_t seed, const ObjectCatalog* catalog) {
  std::mt19937_64 rng(seed);
  DomesticScene scene;
  scene.furniture = make_random_furniture(rng);
  double area = 0;
  for (const auto& s : scene.furniture.supports) area += s.area();
  const int n = std::clamp(std::poisson_distribution<int>(area / 0.16)(rng), 1, 100);
  // Objects go to support surfaces in proportion to their area.
  std::vector<double> weights;
  for (const auto& s : scene.furniture.supports) weights.push_back(s.area());
  std::discrete_distribution<size_t> which(weights.begin(), weights.end());
  std::vector<int> per_surface(scene.furniture.supports.size(), 0);
  for (int i = 0; i < n; ++i) ++per_surface[which(rng)];
  std::vector<std::pair<Eigen::Vector2f, float>> occupied_on_surface;
  for (size_t k = 0; k < per_surface.size(); ++k) {
    occupied_on_surface.clear();  // shelves' boards are apart in height: overlap only per surface
    auto placed = place_objects(scene.furniture.supports[k], per_surface[k],
                                static_cast<uint16_t>(2 + scene.objects.size()), rng, occupied_on_surface, catalog);
    for (auto& o : placed) {
      scene.support_of.push_back(k);
      scene.objects.push_back(std::move(o));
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
