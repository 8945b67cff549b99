#include "graspd/kinematics/robot_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <spdlog/spdlog.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "urdf_pose.hpp"
#include <yaml-cpp/yaml.h>

#include "graspd/common/fingerprint.hpp"

namespace graspd::kinematics {
namespace fs = std::filesystem;

namespace {

using internal::joint_motion;
using internal::to_eigen;

/// m. MoveIt's setup assistant calls a pair "never" when no sample has it touching, and a pair that
/// touches rarely then flips between runs. Here a pair is "never" when, with both grown by this
/// much, no sample has them touching: they never come within 15 cm of each other. 5 cm each (10 cm)
/// flipped the fingers against the upper arm between seeds 1 and 2; with 7.5 cm the shipped robot's
/// matrix is the same for both.
constexpr double kNeverMargin = 0.075;
/// Recorded in the cache: a cache made by another method is computed again.
constexpr const char* kMethod = "adjacent, default, always >= 95 %, never within 0.15 m";

std::pair<std::string, std::string> ordered(const std::string& a, const std::string& b) {
  return a < b ? std::pair{a, b} : std::pair{b, a};
}

}  // namespace

const char* to_string(AllowedReason reason) {
  switch (reason) {
    case AllowedReason::Adjacent: return "adjacent";
    case AllowedReason::Default: return "default";
    case AllowedReason::Always: return "always";
    case AllowedReason::Never: return "never";
  }
  return "?";
}

std::shared_ptr<fcl::CollisionGeometry<double>> fcl_geometry(const LinkShape& s, double margin) {
  switch (s.kind) {
    case LinkShape::Kind::Box: return std::make_shared<fcl::Boxd>(s.size + Eigen::Vector3d::Constant(2 * margin));
    case LinkShape::Kind::Cylinder:
      return std::make_shared<fcl::Cylinderd>(s.size.x() + margin, s.size.y() + 2 * margin);
    case LinkShape::Kind::Sphere: break;
  }
  return std::make_shared<fcl::Sphered>(s.size.x() + margin);
}

std::vector<Sphere> covering_spheres(const LinkShape& s, double margin) {
  std::vector<Sphere> out;
  switch (s.kind) {
    case LinkShape::Kind::Sphere:
      out.push_back({s.T_link_shape.translation(), s.size.x() + margin});
      break;
    case LinkShape::Kind::Box: {
      const Eigen::Vector3d grown = s.size + Eigen::Vector3d::Constant(2 * margin);
      const double piece = std::max(grown.minCoeff(), 0.25 * grown.maxCoeff());
      Eigen::Vector3i n;
      for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::ceil(grown[a] / piece - 1e-9)));
      const Eigen::Vector3d step = grown.cwiseQuotient(n.cast<double>());
      const double radius = 0.5 * step.norm();
      for (int i = 0; i < n.x(); ++i) {
        for (int j = 0; j < n.y(); ++j) {
          for (int k = 0; k < n.z(); ++k) {
            const Eigen::Vector3d local = -0.5 * grown + step.cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
            out.push_back({s.T_link_shape * local, radius});
          }
        }
      }
      break;
    }
    case LinkShape::Kind::Cylinder: {
      const double r = s.size.x() + margin, length = s.size.y() + 2 * margin;
      const int n = std::max(1, static_cast<int>(std::ceil(length / r - 1e-9)));
      const double step = length / n;
      const double radius = std::hypot(r, 0.5 * step);
      for (int i = 0; i < n; ++i) {
        out.push_back({s.T_link_shape * Eigen::Vector3d(0, 0, -0.5 * length + (i + 0.5) * step), radius});
      }
      break;
    }
  }
  return out;
}

double bounding_radius(const LinkShape& s, double margin) {
  switch (s.kind) {
    case LinkShape::Kind::Box: return 0.5 * (s.size + Eigen::Vector3d::Constant(2 * margin)).norm();
    case LinkShape::Kind::Cylinder: return std::hypot(s.size.x() + margin, 0.5 * s.size.y() + margin);
    case LinkShape::Kind::Sphere: break;
  }
  return s.size.x() + margin;
}

bool AllowedCollisions::allowed(const std::string& a, const std::string& b) const {
  return pairs.count(ordered(a, b)) > 0;
}

struct RobotGeometry::Impl {
  /// Every URDF joint in an order where a parent link's pose is known before its child's.
  struct TreeJoint {
    int parent = -1, child = -1;  ///< link indices
    Eigen::Isometry3d T_parent_joint;
    int type = urdf::Joint::FIXED;  // urdf::Joint::{FIXED, REVOLUTE, ...}
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    int group_index = -1;  ///< position in the planning group's q, or -1: held
    double held = 0;
  };
  std::vector<std::string> all_links;  ///< index 0 is the URDF's root
  std::vector<TreeJoint> tree;
  int base = 0;                         ///< the planning group's base link
  std::vector<int> shaped;              ///< indices into all_links of the links with shapes
  std::vector<std::string> names;       ///< their names
  std::vector<std::vector<LinkShape>> shapes;
  std::vector<std::vector<std::shared_ptr<fcl::CollisionGeometryd>>> fcl_shapes;
  /// The same grown by kNeverMargin on every side: a pair is "never" only when it stays that far apart.
  std::vector<std::vector<std::shared_ptr<fcl::CollisionGeometryd>>> padded_shapes;
  std::vector<int> shaped_parent;       ///< the nearest ancestor with shapes (index into names), or -1
  std::vector<bool> on_tool;            ///< per shaped link: the chain's tip link or below it
  /// [shaped link][group joint]: the length of the path from the joint's axis (its origin) to the
  /// link's origin through the joints between, prismatic travel included; -1: the joint does not
  /// move the link.
  std::vector<std::vector<double>> lever;
  KinematicChain chain;
  Eigen::VectorXd home;

  explicit Impl(KinematicChain c) : chain(std::move(c)) {}

  std::vector<Eigen::Isometry3d> poses(const Eigen::VectorXd& q) const {
    std::vector<Eigen::Isometry3d> T_root(all_links.size(), Eigen::Isometry3d::Identity());
    for (const TreeJoint& j : tree) {
      const double v = j.group_index >= 0 ? q[j.group_index] : j.held;
      const bool moves = j.type == urdf::Joint::PRISMATIC || j.type == urdf::Joint::REVOLUTE ||
                         j.type == urdf::Joint::CONTINUOUS;
      T_root[static_cast<size_t>(j.child)] = T_root[static_cast<size_t>(j.parent)] * j.T_parent_joint *
                                             (moves ? joint_motion(j.type == urdf::Joint::PRISMATIC, j.axis, v)
                                                    : Eigen::Isometry3d::Identity());
    }
    const Eigen::Isometry3d T_base_root = T_root[static_cast<size_t>(base)].inverse();
    std::vector<Eigen::Isometry3d> out;
    out.reserve(shaped.size());
    for (int i : shaped) out.push_back(T_base_root * T_root[static_cast<size_t>(i)]);
    return out;
  }

  bool collide(size_t a, size_t b, const std::vector<Eigen::Isometry3d>& T, bool padded = false) const {
    const auto& geometry = padded ? padded_shapes : fcl_shapes;
    fcl::CollisionRequestd request;
    for (size_t i = 0; i < shapes[a].size(); ++i) {
      for (size_t k = 0; k < shapes[b].size(); ++k) {
        fcl::CollisionResultd result;
        fcl::collide(geometry[a][i].get(), T[a] * shapes[a][i].T_link_shape, geometry[b][k].get(),
                     T[b] * shapes[b][k].T_link_shape, request, result);
        if (result.isCollision()) return true;
      }
    }
    return false;
  }
};

RobotGeometry::RobotGeometry(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RobotGeometry::~RobotGeometry() = default;
RobotGeometry::RobotGeometry(RobotGeometry&&) noexcept = default;
RobotGeometry& RobotGeometry::operator=(RobotGeometry&&) noexcept = default;

tl::expected<RobotGeometry, std::string> RobotGeometry::load(const RobotDescription& robot) {
  const auto fail = [&](const std::string& why) { return tl::make_unexpected(robot.urdf_path + ": " + why); };
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(robot.urdf_path);
  if (!model) return fail("not a URDF that urdfdom can read");
  auto impl = std::make_unique<Impl>(robot.chain);
  impl->home = robot.home;
  const auto names = robot.chain.joint_names();

  // Breadth-first from the root: every joint after its parent link's.
  std::map<std::string, int> index;
  std::vector<urdf::LinkConstSharedPtr> order{model->getRoot()};
  index[order[0]->name] = 0;
  for (size_t i = 0; i < order.size(); ++i) {
    for (const auto& joint : order[i]->child_joints) {
      const urdf::LinkConstSharedPtr child = model->getLink(joint->child_link_name);
      index[child->name] = static_cast<int>(order.size());
      order.push_back(child);
      Impl::TreeJoint j;
      j.parent = static_cast<int>(i);
      j.child = index[child->name];
      j.T_parent_joint = to_eigen(joint->parent_to_joint_origin_transform);
      j.type = joint->type;
      j.axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
      if (j.axis.norm() > 0) j.axis.normalize();
      const auto it = std::find(names.begin(), names.end(), joint->name);
      if (it != names.end()) j.group_index = static_cast<int>(it - names.begin());
      if (joint->limits && j.type != urdf::Joint::CONTINUOUS) {
        j.held = std::clamp(0.0, joint->limits->lower, joint->limits->upper);
      }
      impl->tree.push_back(j);
    }
  }
  for (const auto& link : order) impl->all_links.push_back(link->name);
  if (!index.count(robot.chain.base_link())) return fail("no link '" + robot.chain.base_link() + "'");
  impl->base = index[robot.chain.base_link()];

  std::vector<int> shaped_index(order.size(), -1);
  for (size_t i = 0; i < order.size(); ++i) {
    std::vector<LinkShape> link_shapes;
    std::vector<std::shared_ptr<fcl::CollisionGeometryd>> geometry, padded;
    for (const auto& c : order[i]->collision_array) {
      if (!c || !c->geometry) continue;
      LinkShape s;
      s.T_link_shape = to_eigen(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*c->geometry);
          s.kind = LinkShape::Kind::Box;
          s.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& y = static_cast<const urdf::Cylinder&>(*c->geometry);
          s.kind = LinkShape::Kind::Cylinder;
          s.size = Eigen::Vector3d(y.radius, y.length, 0);
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& p = static_cast<const urdf::Sphere&>(*c->geometry);
          s.kind = LinkShape::Kind::Sphere;
          s.size = Eigen::Vector3d(p.radius, 0, 0);
          break;
        }
        default:
          return fail("link '" + order[i]->name + "' has a mesh collision shape: graspd's robot model takes " +
                      "boxes, cylinders and spheres");
      }
      geometry.push_back(fcl_geometry(s));
      padded.push_back(fcl_geometry(s, kNeverMargin));
      link_shapes.push_back(s);
    }
    if (link_shapes.empty()) continue;
    shaped_index[i] = static_cast<int>(impl->shaped.size());
    impl->shaped.push_back(static_cast<int>(i));
    impl->names.push_back(order[i]->name);
    impl->shapes.push_back(std::move(link_shapes));
    impl->fcl_shapes.push_back(std::move(geometry));
    impl->padded_shapes.push_back(std::move(padded));
  }
  // The nearest ancestor with shapes: links without them (frames, the flange) do not separate
  // neighbours.
  std::vector<int> parent_of(order.size(), -1);
  for (const auto& j : impl->tree) parent_of[static_cast<size_t>(j.child)] = j.parent;
  for (int i : impl->shaped) {
    int p = parent_of[static_cast<size_t>(i)];
    while (p >= 0 && shaped_index[static_cast<size_t>(p)] < 0) p = parent_of[static_cast<size_t>(p)];
    impl->shaped_parent.push_back(p >= 0 ? shaped_index[static_cast<size_t>(p)] : -1);
    int up = i;
    while (up >= 0 && order[static_cast<size_t>(up)]->name != robot.chain.tip_link()) up = parent_of[static_cast<size_t>(up)];
    impl->on_tool.push_back(up >= 0);
  }
  // Walk from every link up to the root; a group joint on the way moves it, by the path between.
  std::vector<int> joint_of(order.size(), -1);  // the tree joint whose child a link is
  for (size_t k = 0; k < impl->tree.size(); ++k) joint_of[static_cast<size_t>(impl->tree[k].child)] = static_cast<int>(k);
  const auto& group = robot.chain.joints();
  for (int i : impl->shaped) {
    std::vector<double> lever(group.size(), -1);
    double length = 0;
    for (int link = i; link != impl->base && joint_of[static_cast<size_t>(link)] >= 0;) {
      const Impl::TreeJoint& j = impl->tree[static_cast<size_t>(joint_of[static_cast<size_t>(link)])];
      double travel = 0;
      if (j.type == urdf::Joint::PRISMATIC) {
        travel = j.group_index >= 0 ? std::max(std::abs(group[static_cast<size_t>(j.group_index)].lower),
                                               std::abs(group[static_cast<size_t>(j.group_index)].upper))
                                    : std::abs(j.held);
      }
      if (j.group_index >= 0) lever[static_cast<size_t>(j.group_index)] = length;
      length += j.T_parent_joint.translation().norm() + travel;
      link = j.parent;
    }
    impl->lever.push_back(std::move(lever));
  }
  return RobotGeometry(std::move(impl));
}

bool RobotGeometry::on_tool(size_t link) const { return impl_->on_tool[link]; }

double RobotGeometry::speed_bound(size_t link, int joint, double margin) const {
  const double lever = impl_->lever[link][static_cast<size_t>(joint)];
  if (lever < 0) return 0;
  if (impl_->chain.joints()[static_cast<size_t>(joint)].type == Joint::Type::Prismatic) return 1;
  double extent = 0;
  for (const LinkShape& s : impl_->shapes[link]) {
    extent = std::max(extent, s.T_link_shape.translation().norm() + bounding_radius(s, margin));
  }
  return lever + extent;
}

const KinematicChain& RobotGeometry::chain() const { return impl_->chain; }
const std::vector<std::string>& RobotGeometry::links() const { return impl_->names; }
const std::vector<LinkShape>& RobotGeometry::shapes(size_t link) const { return impl_->shapes[link]; }
std::vector<Eigen::Isometry3d> RobotGeometry::link_poses(const Eigen::VectorXd& q) const { return impl_->poses(q); }

bool RobotGeometry::links_collide(size_t a, size_t b, const std::vector<Eigen::Isometry3d>& poses) const {
  return impl_->collide(a, b, poses);
}

double RobotGeometry::links_distance(size_t a, size_t b, const std::vector<Eigen::Isometry3d>& T) const {
  const auto& shapes = impl_->shapes;
  const auto& geometry = impl_->fcl_shapes;
  double nearest = std::numeric_limits<double>::infinity();
  fcl::DistanceRequestd request;
  for (size_t i = 0; i < shapes[a].size(); ++i) {
    for (size_t k = 0; k < shapes[b].size(); ++k) {
      fcl::DistanceResultd result;
      fcl::distance(geometry[a][i].get(), T[a] * shapes[a][i].T_link_shape, geometry[b][k].get(),
                    T[b] * shapes[b][k].T_link_shape, request, result);
      nearest = std::min(nearest, std::max(0.0, result.min_distance));
    }
  }
  return nearest;
}

std::optional<std::pair<std::string, std::string>> RobotGeometry::self_collision(
    const Eigen::VectorXd& q, const AllowedCollisions& allowed) const {
  return self_collision(impl_->poses(q), allowed);
}

std::optional<std::pair<std::string, std::string>> RobotGeometry::self_collision(
    const std::vector<Eigen::Isometry3d>& T, const AllowedCollisions& allowed) const {
  const auto& names = impl_->names;
  for (size_t a = 0; a < names.size(); ++a) {
    for (size_t b = a + 1; b < names.size(); ++b) {
      if (allowed.allowed(names[a], names[b])) continue;
      if (impl_->collide(a, b, T)) return ordered(names[a], names[b]);
    }
  }
  return std::nullopt;
}

AllowedCollisions RobotGeometry::compute_allowed_collisions(int samples, uint64_t seed) const {
  const auto& names = impl_->names;
  const size_t n = names.size();
  AllowedCollisions out;
  out.samples = samples;
  for (size_t i = 0; i < n; ++i) {
    const int p = impl_->shaped_parent[i];
    if (p >= 0) out.pairs[ordered(names[i], names[static_cast<size_t>(p)])] = AllowedReason::Adjacent;
  }
  const auto home = impl_->poses(impl_->home);
  std::vector<std::pair<size_t, size_t>> open;  // the pairs left to sample
  for (size_t a = 0; a < n; ++a) {
    for (size_t b = a + 1; b < n; ++b) {
      if (out.allowed(names[a], names[b])) continue;
      if (impl_->collide(a, b, home)) {
        out.pairs[ordered(names[a], names[b])] = AllowedReason::Default;
      } else {
        open.emplace_back(a, b);
      }
    }
  }
  std::vector<int> hits(open.size(), 0), near(open.size(), 0);
  std::mt19937_64 rng(seed);
  for (int s = 0; s < samples; ++s) {
    const auto T = impl_->poses(random_configuration(impl_->chain, rng));
    for (size_t k = 0; k < open.size(); ++k) {
      if (!impl_->collide(open[k].first, open[k].second, T, true)) continue;
      ++near[k];
      if (impl_->collide(open[k].first, open[k].second, T)) ++hits[k];
    }
  }
  for (size_t k = 0; k < open.size(); ++k) {
    const auto key = ordered(names[open[k].first], names[open[k].second]);
    if (near[k] == 0) out.pairs[key] = AllowedReason::Never;
    else if (hits[k] >= 0.95 * samples) out.pairs[key] = AllowedReason::Always;
  }
  return out;
}

tl::expected<AllowedCollisions, std::string> cached_allowed_collisions(const RobotGeometry& geometry,
                                                                       const RobotDescription& robot,
                                                                       const std::string& cache_path, int samples) {
  const std::string fingerprint = file_fingerprint(robot.urdf_path).value_or("");
  if (fs::exists(cache_path)) {
    try {
      const YAML::Node root = YAML::LoadFile(cache_path);
      if (root["urdf_fingerprint"].as<std::string>("") == fingerprint &&
          root["method"].as<std::string>("") == kMethod) {
        AllowedCollisions cached;
        cached.urdf_fingerprint = fingerprint;
        cached.samples = root["samples"].as<int>(0);
        for (const auto& p : root["pairs"]) {
          const auto v = p.as<std::vector<std::string>>();
          if (v.size() != 3) return tl::make_unexpected(cache_path + ": a pair is [link, link, reason]");
          std::optional<AllowedReason> reason;
          for (AllowedReason r : {AllowedReason::Adjacent, AllowedReason::Default, AllowedReason::Always,
                                  AllowedReason::Never}) {
            if (v[2] == to_string(r)) reason = r;
          }
          if (!reason) {
            return tl::make_unexpected(cache_path + ": '" + v[2] +
                                       "' is not a reason (adjacent, default, always or never)");
          }
          cached.pairs[ordered(v[0], v[1])] = *reason;
        }
        return cached;
      }
      spdlog::info("{} was computed for another URDF or by another method: computing the allowed collisions again",
                   cache_path);
    } catch (const YAML::Exception& e) {
      return tl::make_unexpected(cache_path + ": " + e.what());
    }
  }
  AllowedCollisions computed = geometry.compute_allowed_collisions(samples, 1);
  computed.urdf_fingerprint = fingerprint;
  std::ofstream out(cache_path);
  out << "# The allowed-collision matrix of " << fs::path(robot.urdf_path).filename().string()
      << ", computed by sampling (graspd kinematics::RobotGeometry::compute_allowed_collisions)\n"
      << "# and cached here (graspd-robot prints it); it is computed again when the URDF or the method changes.\n"
      << "urdf_fingerprint: \"" << fingerprint << "\"\nmethod: \"" << kMethod << "\"\nsamples: " << computed.samples
      << "\npairs:\n";
  for (const auto& [pair, reason] : computed.pairs) {
    out << "  - [" << pair.first << ", " << pair.second << ", " << to_string(reason) << "]\n";
  }
  if (!out) spdlog::warn("cannot write {}: the allowed collisions are computed again next time", cache_path);
  return computed;
}

}  // namespace graspd::kinematics
