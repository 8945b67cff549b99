#include "graspd/sim/tabletop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "graspd/sim/objects.hpp"

namespace graspd::sim {

RayCastScene TabletopScene::ray_cast_scene() const {
  RayCastScene scene;
  scene.add(table, T_world_table, 1);
  for (const auto& o : objects) scene.add(o.visual.triangles.empty() ? o.mesh : o.visual, o.T_world_object, o.id);
  scene.commit();
  return scene;
}

SceneObject random_object(std::mt19937_64& rng) { return ObjectCatalog::procedural().draw(rng); }

PlacementStats& PlacementStats::operator+=(const PlacementStats& other) {
  requested += other.requested;
  placed += other.placed;
  attempts += other.attempts;
  no_room += other.no_room;
  moving += other.moving;
  left_workspace += other.left_workspace;
  intersecting += other.intersecting;
  settle_wall_time_s += other.settle_wall_time_s;
  return *this;
}

namespace {

/// A rotation uniform over SO(3): a normalised 4-D Gaussian is a uniform unit quaternion.
Eigen::Matrix3f random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<float> n01(0.0f, 1.0f);
  Eigen::Quaternionf q;
  do {
    q.coeffs() << n01(rng), n01(rng), n01(rng), n01(rng);
  } while (q.norm() < 1e-6f);
  return q.normalized().toRotationMatrix();
}

/// The x-y footprint of a placed object: centre and radius of its world bounds.
std::pair<Eigen::Vector2f, float> footprint(const SceneObject& o) {
  const Eigen::AlignedBox3f b = o.mesh.transformed(o.T_world_object).bounds();
  return {b.center().head<2>(), 0.5f * b.sizes().head<2>().norm()};
}

/// The height objects dropped over (centre, radius) fall onto: the support or the highest object below.
float ground_under(const std::vector<SceneObject>& placed, const Eigen::Vector2f& centre, float radius, float support) {
  float top = support;
  for (const auto& o : placed) {
    const auto [c, r] = footprint(o);
    if ((c - centre).norm() < r + radius) top = std::max(top, o.mesh.transformed(o.T_world_object).bounds().max().z());
  }
  return top;
}

}  // namespace

std::vector<SceneObject> place_objects(const SupportSurface& surface, int n, uint16_t first_id, std::mt19937_64& rng,
                                       std::vector<std::pair<Eigen::Vector2f, float>>& occupied,
                                       const std::vector<TriangleMesh>& furniture, const PlacementOptions& options,
                                       PlacementStats* stats) {
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const Eigen::Rotation2Df yaw_surface(static_cast<float>(surface.yaw));
  const float drop = options.settle ? static_cast<float>(options.settle_config.drop_height) : 0.0f;
  const int attempts = options.settle ? static_cast<int>(std::ceil(options.attempts_per_object * n)) : n;
  PlacementStats local;
  local.requested = std::max(n, 0);
  std::vector<SceneObject> placed;
  for (int k = 0; k < attempts && static_cast<int>(placed.size()) < n; ++k) {
    ++local.attempts;
    bool found = false;
    SceneObject candidate;
    for (int attempt = 0; attempt < 100 && !found; ++attempt) {
      SceneObject o = options.catalog != nullptr ? options.catalog->draw(rng) : random_object(rng);
      o.T_world_object = Eigen::Isometry3f::Identity();
      o.T_world_object.linear() =
          u01(rng) < options.rotated_fraction
              ? random_rotation(rng)
              : Eigen::AngleAxisf(2 * static_cast<float>(M_PI) * u01(rng), Eigen::Vector3f::UnitZ()).toRotationMatrix();
      const Eigen::AlignedBox3f b = o.mesh.transformed(o.T_world_object).bounds();  // rotated, about the centre
      const float radius = 0.5f * b.sizes().head<2>().norm();
      const Eigen::Vector2f local_xy((u01(rng) - 0.5f) * static_cast<float>(surface.size.x()),
                                     (u01(rng) - 0.5f) * static_cast<float>(surface.size.y()));
      const Eigen::Vector2f centre = surface.centre.head<2>().cast<float>() + yaw_surface * local_xy;
      bool overlaps = false;
      if (!options.pile) {
        for (const auto& [c, r] : occupied) overlaps |= (c - centre).norm() < r + radius + 0.01f;
      }
      if (overlaps) continue;
      const float base = ground_under(placed, centre, radius, static_cast<float>(surface.centre.z())) + drop;
      if (base + b.sizes().z() > surface.centre.z() + surface.clearance - 0.02) continue;
      o.T_world_object.translation() = Eigen::Vector3f(centre.x() - b.center().x(), centre.y() - b.center().y(),
                                                       base - b.min().z());
      candidate = std::move(o);
      found = true;
    }
    if (!found) {
      ++local.no_room;
      continue;
    }
    if (options.settle) {
      const SettleReport r = settle_objects({candidate}, surface, placed, furniture, options.settle_config);
      local.settle_wall_time_s += r.wall_time_s;
      const SettleOutcome& outcome = r.objects.front();
      local.moving += outcome.moving;
      local.left_workspace += !outcome.moving && (outcome.left_workspace || outcome.below_support);
      local.intersecting += !outcome.moving && !outcome.left_workspace && !outcome.below_support && outcome.intersects;
      if (!outcome.accepted()) continue;
      candidate.T_world_object = outcome.T_world_object;
    }
    candidate.id = static_cast<uint16_t>(first_id + placed.size());
    occupied.push_back(footprint(candidate));
    placed.push_back(std::move(candidate));
  }
  local.placed = static_cast<int>(placed.size());
  if (stats != nullptr) *stats += local;
  return placed;
}

TabletopScene make_tabletop_scene(int n, uint64_t seed, const PlacementOptions& options) {
  std::mt19937_64 rng(seed);
  TabletopScene scene;
  const Eigen::Vector3f table_size(1.0f, 0.8f, 0.04f);
  scene.table = make_box(table_size);
  scene.T_world_table.translation() = Eigen::Vector3f(static_cast<float>(scene.workspace_centre.x()), 0.0f,
                                                      static_cast<float>(scene.table_height) - 0.5f * table_size.z());
  const SupportSurface workspace{scene.workspace_centre, {scene.workspace_size, scene.workspace_size}, 0.0};
  std::vector<std::pair<Eigen::Vector2f, float>> occupied;
  scene.objects = place_objects(workspace, n, 2, rng, occupied, {scene.table.transformed(scene.T_world_table)}, options,
                                &scene.placement);
  return scene;
}

RayCastScene DomesticScene::ray_cast_scene() const {
  RayCastScene scene;
  for (const auto& part : furniture.parts) scene.add(part, Eigen::Isometry3f::Identity(), 1);
  for (const auto& o : objects) scene.add(o.visual.triangles.empty() ? o.mesh : o.visual, o.T_world_object, o.id);
  scene.commit();
  return scene;
}

DomesticScene make_domestic_scene(uint64_t seed, const PlacementOptions& options) {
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
                                static_cast<uint16_t>(2 + scene.objects.size()), rng, occupied_on_surface,
                                scene.furniture.parts, options, &scene.placement);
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

Eigen::Isometry3d robot_base_pose(const TabletopScene& scene, double radius, double clearance) {
  double near_edge = scene.workspace_centre.x();
  for (const Eigen::Vector3f& v : scene.table.vertices) {
    near_edge = std::min(near_edge, static_cast<double>((scene.T_world_table * v).x()));
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(near_edge - radius - clearance, scene.workspace_centre.y(), 0);
  return T;
}

Eigen::Isometry3d robot_base_pose(const TabletopScene& scene, const Eigen::Isometry3d& T_world_camera, double radius,
                                  double clearance) {
  Eigen::AlignedBox2d top;
  for (const Eigen::Vector3f& v : scene.table.vertices) top.extend((scene.T_world_table * v).cast<double>().head<2>());
  const Eigen::Vector2d centre = scene.workspace_centre.head<2>();
  Eigen::Vector2d back = T_world_camera.translation().head<2>() - centre;
  if (back.norm() < 1e-6) back = -Eigen::Vector2d::UnitX();
  // The edge the horizontal line from the centre to the camera leaves the table through; the
  // robot stands square to it, in front of the centre, as close as its base lets it.
  const Eigen::Vector2d half = 0.5 * top.sizes();
  const Eigen::Vector2d off = centre - top.center();
  const auto exit_along = [&](int axis) {
    if (std::abs(back[axis]) < 1e-12) return std::numeric_limits<double>::infinity();
    return ((back[axis] > 0 ? half[axis] : -half[axis]) - off[axis]) / back[axis];
  };
  const int axis = exit_along(0) <= exit_along(1) ? 0 : 1;
  const double side = back[axis] > 0 ? 1.0 : -1.0;
  Eigen::Vector2d at = centre;
  at[axis] = top.center()[axis] + side * (half[axis] + radius + clearance);
  Eigen::Vector2d ahead = Eigen::Vector2d::Zero();
  ahead[axis] = -side;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::atan2(ahead.y(), ahead.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(at.x(), at.y(), 0);
  return T;
}

}  // namespace graspd::sim
