#include "graspd/sim/furniture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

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

/// The wall behind furniture at pose T whose back face is at local y = back.
WallPlane wall_behind(const Eigen::Isometry3d& T, double back) {
  return {T * Eigen::Vector3d(0, back, 0), T.linear() * -Eigen::Vector3d::UnitY()};
}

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
  f.walls.push_back(wall_behind(T, depth / 2 + wall));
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
  f.walls.push_back(wall_behind(T, depth / 2));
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

std::vector<Eigen::Vector2d> footprint_outline(const Furniture& f) {
  std::vector<Eigen::Vector2d> points;
  for (const auto& part : f.parts)
    for (const auto& v : part.vertices) points.push_back(v.head<2>().cast<double>());
  return convex_hull_2d(std::move(points));
}

Eigen::Isometry3d robot_camera_pose(const Furniture& f, const SupportSurface& target, std::mt19937_64& rng,
                                    const RobotCameraRanges& ranges) {
  constexpr int kSamples = 10000;
  const std::vector<Eigen::Vector2d> outline = footprint_outline(f);
  // How far each wall's furthest part stands into the room: cameras stand further out.
  std::vector<double> front;
  for (const auto& wall : f.walls) {
    double d = 0;
    for (const auto& v : outline) d = std::max(d, wall.distance({v.x(), v.y(), 0}));
    front.push_back(d);
  }
  const Eigen::Vector2d lo = f.footprint.min().array() - ranges.max_distance;
  const Eigen::Vector2d hi = f.footprint.max().array() + ranges.max_distance;
  // Rejection sampling: uniform over the camera-origin region.
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::Vector3d position(uniform(rng, lo.x(), hi.x()), uniform(rng, lo.y(), hi.y()),
                                   uniform(rng, ranges.min_height, ranges.max_height));
    const double d = distance_to_outline(outline, position.head<2>());
    if (d < ranges.min_distance || d > ranges.max_distance) continue;
    bool clear = true;
    for (std::size_t w = 0; w < f.walls.size(); ++w) {
      const double to_wall = f.walls[w].distance(position);
      clear &= to_wall >= ranges.min_wall_distance && to_wall > front[w];
    }
    if (!clear) continue;
    const Eigen::Vector2d local(uniform(rng, -0.5, 0.5) * (target.size.x() + 2 * ranges.look_dilation),
                                uniform(rng, -0.5, 0.5) * (target.size.y() + 2 * ranges.look_dilation));
    const Eigen::Vector2d offset = Eigen::Rotation2Dd(target.yaw) * local;
    const Eigen::Vector3d look(target.centre.x() + offset.x(), target.centre.y() + offset.y(),
                               target.centre.z() + uniform(rng, -ranges.look_below, ranges.look_above));
    const Eigen::Vector3d v = position - look;
    const double distance = v.norm();
    return camera_on_sphere(look, distance, std::acos(std::clamp(v.z() / distance, -1.0, 1.0)),
                            std::atan2(v.y(), v.x()));
  }
  throw std::runtime_error("robot_camera_pose: no camera position in the camera-origin region of the " + f.kind +
                           " (distance range, walls) in " + std::to_string(kSamples) + " samples");
}

Eigen::Isometry3d robot_base_pose(const Furniture& f, const Eigen::Isometry3d& T_world_camera, double radius,
                                  double clearance) {
  const Eigen::Vector3d view = T_world_camera.linear().col(2);  // the optical axis
  Eigen::Vector2d ahead(view.x(), view.y());
  ahead = ahead.norm() > 1e-6 ? ahead.normalized() : Eigen::Vector2d::UnitX();
  const std::vector<Eigen::Vector2d> outline = footprint_outline(f);
  Eigen::Vector2d at = T_world_camera.translation().head<2>();
  const auto clear = [&](const Eigen::Vector2d& p) {
    if (distance_to_outline(outline, p) < radius + clearance) return false;
    for (const auto& wall : f.walls) {
      if (wall.distance({p.x(), p.y(), 0}) < radius + clearance) return false;
    }
    return true;
  };
  // Back out of the furniture (1 cm at a time, up to 3 m), or up to it as a mobile robot drives up
  // to what it grasps from.
  for (int step = 0; step < 300 && !clear(at); ++step) at -= 0.01 * ahead;
  for (int step = 0; step < 300 && clear(at + 0.01 * ahead); ++step) at += 0.01 * ahead;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::atan2(ahead.y(), ahead.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(at.x(), at.y(), 0);
  return T;
}

}  // namespace graspd::sim
