#include "graspd/sim/furniture.hpp"

#include <cmath>

#include "graspd/sim/tabletop.hpp"

namespace graspd::sim {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

/// Adds a part given in the furniture's local frame, centred at `centre`, under pose T.
void add_part(Furniture& f, const Eigen::Isometry3d& T, const Eigen::Vector3d& centre, const TriangleMesh& mesh) {
  Eigen::Isometry3f local = Eigen::Isometry3f::Identity();
  local.translation() = centre.cast<float>();
  TriangleMesh part = mesh.transformed(T.cast<float>() * local);
  for (const auto& v : part.vertices) f.footprint.extend(v.head<2>().cast<double>());
  f.parts.push_back(std::move(part));
}

/// Adds a box part (centre and size in the furniture's local frame).
void add_box(Furniture& f, const Eigen::Isometry3d& T, const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
  add_part(f, T, centre, make_box(size.cast<float>()));
}

Eigen::Isometry3d random_yaw(std::mt19937_64& rng) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(uniform(rng, 0, 2 * M_PI), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

double yaw_of(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

}  // namespace

Furniture make_table(std::mt19937_64& rng) {
  Furniture f;
  f.kind = "table";
  const Eigen::Isometry3d T = random_yaw(rng);
  const double h = uniform(rng, 0.4, 1.1), lx = uniform(rng, 0.5, 1.4), ly = uniform(rng, 0.4, 0.9), top = 0.03;
  add_box(f, T, {0, 0, h - top / 2}, {lx, ly, top});
  for (int sx : {-1, 1})
    for (int sy : {-1, 1}) add_box(f, T, {sx * (lx / 2 - 0.04), sy * (ly / 2 - 0.04), (h - top) / 2}, {0.04, 0.04, h - top});
  f.supports.push_back({T * Eigen::Vector3d(0, 0, h), {lx - 0.04, ly - 0.04}, yaw_of(T)});
  return f;
}

Furniture make_round_table(std::mt19937_64& rng) {
  Furniture f;
  f.kind = "round_table";
  const Eigen::Isometry3d T = random_yaw(rng);
  const double h = uniform(rng, 0.4, 1.1), r = uniform(rng, 0.3, 0.6), top = 0.03;
  add_part(f, T, {0, 0, h - top / 2}, make_cylinder(static_cast<float>(r), static_cast<float>(top), 24));
  add_box(f, T, {0, 0, (h - top) / 2}, {0.08, 0.08, h - top});
  // The square inscribed in the disc is the workspace.
  f.supports.push_back({T * Eigen::Vector3d(0, 0, h), {r * std::sqrt(2.0) - 0.04, r * std::sqrt(2.0) - 0.04}, yaw_of(T)});
  return f;
}

Furniture make_shelf(std::mt19937_64& rng) {
  Furniture f;
  f.kind = "shelf";
  f.against_wall = true;
  const Eigen::Isometry3d T = random_yaw(rng);
  const int levels = std::uniform_int_distribution<int>(2, 6)(rng);
  const double height = uniform(rng, 0.3 * levels + 0.2, std::min(2.0, 0.4 * levels + 0.4));
  const double width = uniform(rng, 0.5, 1.2), depth = uniform(rng, 0.3, 0.5), board = 0.02, wall = 0.02;
  add_box(f, T, {-width / 2 - wall / 2, 0, height / 2}, {wall, depth, height});   // side walls
  add_box(f, T, {width / 2 + wall / 2, 0, height / 2}, {wall, depth, height});
  add_box(f, T, {0, depth / 2 + wall / 2, height / 2}, {width + 2 * wall, wall, height});  // back panel (+y)
  const double lowest = 0.1, spacing = (height - lowest) / levels;
  for (int i = 0; i <= levels; ++i) {
    const double z = lowest + i * spacing;
    add_box(f, T, {0, 0, z - board / 2}, {width, depth, board});
    if (i < levels) {
      SupportSurface s{T * Eigen::Vector3d(0, 0, z), {width - 0.04, depth - 0.04}, yaw_of(T)};
      s.clearance = spacing - board;
      f.supports.push_back(s);
    }
  }
  return f;
}

Furniture make_sideboard(std::mt19937_64& rng) {
  Furniture f;
  f.kind = "sideboard";
  f.against_wall = true;
  const Eigen::Isometry3d T = random_yaw(rng);
  const double h = uniform(rng, 0.6, 0.9), width = uniform(rng, 0.8, 1.6), depth = uniform(rng, 0.35, 0.5);
  add_box(f, T, {0, 0, h / 2}, {width, depth, h});  // the closed body
  f.supports.push_back({T * Eigen::Vector3d(0, 0, h), {width - 0.04, depth - 0.04}, yaw_of(T)});
  return f;
}

Furniture make_random_furniture(std::mt19937_64& rng) {
  switch (std::uniform_int_distribution<int>(0, 3)(rng)) {
    case 0: return make_table(rng);
    case 1: return make_round_table(rng);
    case 2: return make_shelf(rng);
    default: return make_sideboard(rng);
  }
}

Eigen::Isometry3d robot_camera_pose(const Furniture& f, const SupportSurface& target, std::mt19937_64& rng) {
  // The open side: anywhere around a table; for furniture at a wall, the front half (local -y).
  const Eigen::Vector2d centre = f.footprint.center();
  const double front = target.yaw - M_PI / 2;  // local -y in world
  const double bearing = f.against_wall ? front + uniform(rng, -M_PI / 3, M_PI / 3) : uniform(rng, 0, 2 * M_PI);
  const Eigen::Vector2d dir(std::cos(bearing), std::sin(bearing));
  // Distance from the footprint's boundary along the bearing (footprint as its bounding box).
  const Eigen::Vector2d half = 0.5 * f.footprint.sizes();
  const double to_edge = std::min(std::abs(dir.x()) > 1e-9 ? half.x() / std::abs(dir.x()) : 1e9,
                                  std::abs(dir.y()) > 1e-9 ? half.y() / std::abs(dir.y()) : 1e9);
  const Eigen::Vector2d xy = centre + dir * (to_edge + uniform(rng, 0.1, 1.0));
  const Eigen::Vector3d position(xy.x(), xy.y(), uniform(rng, 1.0, 1.55));
  // Look at a point of the support dilated by 5 cm, between -0.05 and +0.2 m of its height.
  const Eigen::Vector2d local(uniform(rng, -0.5, 0.5) * (target.size.x() + 0.1), uniform(rng, -0.5, 0.5) * (target.size.y() + 0.1));
  const Eigen::Vector2d offset = Eigen::Rotation2Dd(target.yaw) * local;
  const Eigen::Vector3d look(target.centre.x() + offset.x(), target.centre.y() + offset.y(),
                             target.centre.z() + uniform(rng, -0.05, 0.2));
  const Eigen::Vector3d d = position - look;
  const double distance = d.norm();
  return camera_on_sphere(look, distance, std::acos(std::clamp(d.z() / distance, -1.0, 1.0)), std::atan2(d.y(), d.x()));
}

}  // namespace graspd::sim
