#include "graspd/kinematics/chain.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "urdf_pose.hpp"

namespace graspd::kinematics {
namespace {

using internal::to_eigen;

Eigen::Isometry3d motion(const Joint& j, double q) {
  return internal::joint_motion(j.type == Joint::Type::Prismatic, j.axis, q);
}

struct ChainParts {
  std::vector<Joint> joints;
  Eigen::Isometry3d T_last_tip = Eigen::Isometry3d::Identity();
};

/// The joints from base_link down to tip_link, fixed joints folded into the next moving joint's
/// offset (or into the tip's).
tl::expected<ChainParts, std::string> read_chain(const urdf::ModelInterface& model, const std::string& base_link,
                                                 const std::string& tip_link) {
  const auto fail = [](const std::string& why) { return tl::make_unexpected(why); };
  if (!model.getLink(base_link)) return fail("the URDF has no link '" + base_link + "'");
  if (!model.getLink(tip_link)) return fail("the URDF has no link '" + tip_link + "'");
  std::vector<urdf::JointConstSharedPtr> path;  // tip first
  for (urdf::LinkConstSharedPtr link = model.getLink(tip_link); link->name != base_link;) {
    const urdf::JointConstSharedPtr joint = link->parent_joint;
    if (!joint) return fail("'" + tip_link + "' is not below '" + base_link + "' in the URDF");
    path.push_back(joint);
    link = model.getLink(joint->parent_link_name);
    if (!link) return fail("the URDF has no link '" + joint->parent_link_name + "'");
  }
  std::reverse(path.begin(), path.end());

  ChainParts parts;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();  // fixed offsets since the last moving joint
  for (const auto& uj : path) {
    pending = pending * to_eigen(uj->parent_to_joint_origin_transform);
    if (uj->type == urdf::Joint::FIXED) continue;
    if (uj->mimic) return fail("joint '" + uj->name + "' mimics another: not a chain graspd can plan with");
    Joint j;
    j.name = uj->name;
    switch (uj->type) {
      case urdf::Joint::REVOLUTE: j.type = Joint::Type::Revolute; break;
      case urdf::Joint::CONTINUOUS: j.type = Joint::Type::Continuous; break;
      case urdf::Joint::PRISMATIC: j.type = Joint::Type::Prismatic; break;
      default: return fail("joint '" + uj->name + "' is floating or planar: not a chain graspd can plan with");
    }
    const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
    if (axis.norm() < 1e-9) return fail("joint '" + uj->name + "' has no axis");
    j.axis = axis.normalized();
    j.T_previous_joint = pending;
    pending = Eigen::Isometry3d::Identity();
    if (j.type == Joint::Type::Continuous) {
      j.lower = -std::numeric_limits<double>::infinity();
      j.upper = std::numeric_limits<double>::infinity();
    } else {
      if (!uj->limits) return fail("joint '" + uj->name + "' has no <limit>");
      j.lower = uj->limits->lower;
      j.upper = uj->limits->upper;
      if (!(j.lower <= j.upper)) return fail("joint '" + uj->name + "': lower limit above the upper");
    }
    if (uj->limits) {
      j.max_velocity = uj->limits->velocity;
      j.max_effort = uj->limits->effort;
    }
    parts.joints.push_back(j);
  }
  if (parts.joints.empty()) return fail("no moving joint between '" + base_link + "' and '" + tip_link + "'");
  parts.T_last_tip = pending;
  return parts;
}

}  // namespace

KinematicChain::KinematicChain(std::string base_link, std::string tip_link, std::vector<Joint> joints,
                               const Eigen::Isometry3d& T_last_tcp)
    : base_link_(std::move(base_link)), tip_link_(std::move(tip_link)), joints_(std::move(joints)),
      T_last_tcp_(T_last_tcp) {
  // Every offset after the first joint's origin can point anywhere; a prismatic joint adds its
  // travel (its range's larger end).
  reach_ = T_last_tcp_.translation().norm();
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (i > 0) reach_ += joints_[i].T_previous_joint.translation().norm();
    if (joints_[i].type == Joint::Type::Prismatic) {
      reach_ += std::max(std::abs(joints_[i].lower), std::abs(joints_[i].upper));
    }
  }
}

tl::expected<KinematicChain, std::string> KinematicChain::from_urdf_string(const std::string& urdf_xml,
                                                                           const std::string& base_link,
                                                                           const std::string& tip_link,
                                                                           const Eigen::Isometry3d& T_tip_tcp) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) return tl::make_unexpected(std::string("not a URDF that urdfdom can read"));
  auto parts = read_chain(*model, base_link, tip_link);
  if (!parts) return tl::make_unexpected(parts.error());
  return KinematicChain(base_link, tip_link, std::move(parts->joints), parts->T_last_tip * T_tip_tcp);
}

tl::expected<KinematicChain, std::string> KinematicChain::from_urdf_file(const std::string& urdf_path,
                                                                         const std::string& base_link,
                                                                         const std::string& tip_link,
                                                                         const Eigen::Isometry3d& T_tip_tcp) {
  if (!std::filesystem::exists(urdf_path)) return tl::make_unexpected(urdf_path + ": no such file");
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdf_path);
  if (!model) return tl::make_unexpected(urdf_path + ": not a URDF that urdfdom can read");
  auto parts = read_chain(*model, base_link, tip_link);
  if (!parts) return tl::make_unexpected(urdf_path + ": " + parts.error());
  return KinematicChain(base_link, tip_link, std::move(parts->joints), parts->T_last_tip * T_tip_tcp);
}

std::vector<std::string> KinematicChain::joint_names() const {
  std::vector<std::string> names;
  for (const Joint& j : joints_) names.push_back(j.name);
  return names;
}

Eigen::Vector3d KinematicChain::root() const { return joints_.front().T_previous_joint.translation(); }

Eigen::Isometry3d KinematicChain::forward(const Eigen::VectorXd& q) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (size_t i = 0; i < joints_.size(); ++i) {
    T = T * joints_[i].T_previous_joint * motion(joints_[i], q[static_cast<Eigen::Index>(i)]);
  }
  return T * T_last_tcp_;
}

Eigen::Isometry3d KinematicChain::forward(const Eigen::VectorXd& q,
                                          Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian) const {
  const auto n = static_cast<Eigen::Index>(joints_.size());
  jacobian.resize(6, n);
  Eigen::Matrix3Xd axes(3, n), origins(3, n);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Joint& j = joints_[static_cast<size_t>(i)];
    T = T * j.T_previous_joint;
    axes.col(i) = T.linear() * j.axis;
    origins.col(i) = T.translation();
    T = T * motion(j, q[i]);
  }
  T = T * T_last_tcp_;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (joints_[static_cast<size_t>(i)].type == Joint::Type::Prismatic) {
      jacobian.col(i) << axes.col(i), Eigen::Vector3d::Zero();
    } else {
      jacobian.col(i) << axes.col(i).cross(T.translation() - origins.col(i)), axes.col(i);
    }
  }
  return T;
}

bool KinematicChain::within_limits(const Eigen::VectorXd& q, double tolerance) const {
  if (q.size() != dof()) return false;
  for (size_t i = 0; i < joints_.size(); ++i) {
    const double v = q[static_cast<Eigen::Index>(i)];
    if (!std::isfinite(v) || v < joints_[i].lower - tolerance || v > joints_[i].upper + tolerance) return false;
  }
  return true;
}

Eigen::VectorXd KinematicChain::clamped(Eigen::VectorXd q) const {
  for (size_t i = 0; i < joints_.size(); ++i) {
    auto& v = q[static_cast<Eigen::Index>(i)];
    v = std::clamp(v, joints_[i].lower, joints_[i].upper);
  }
  return q;
}

Eigen::VectorXd KinematicChain::middle() const {
  Eigen::VectorXd q(dof());
  for (size_t i = 0; i < joints_.size(); ++i) {
    const Joint& j = joints_[i];
    q[static_cast<Eigen::Index>(i)] = j.type == Joint::Type::Continuous ? 0.0 : 0.5 * (j.lower + j.upper);
  }
  return q;
}

Eigen::VectorXd random_configuration(const KinematicChain& chain, std::mt19937_64& rng) {
  Eigen::VectorXd q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const Joint& j = chain.joints()[static_cast<size_t>(i)];
    const bool bounded = std::isfinite(j.lower) && std::isfinite(j.upper);
    std::uniform_real_distribution<double> d(bounded ? j.lower : -M_PI, bounded ? j.upper : M_PI);
    q[i] = d(rng);
  }
  return q;
}

}  // namespace graspd::kinematics
