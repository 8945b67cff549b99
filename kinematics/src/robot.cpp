#include "graspd/kinematics/robot.hpp"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "graspd/common/paths.hpp"

namespace graspd::kinematics {
namespace fs = std::filesystem;

namespace {

Eigen::Isometry3d pose_from_yaml(const YAML::Node& node) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (!node) return T;
  const auto xyz = node["xyz"].as<std::vector<double>>(std::vector<double>{0, 0, 0});
  const auto rpy = node["rpy"].as<std::vector<double>>(std::vector<double>{0, 0, 0});
  if (xyz.size() != 3 || rpy.size() != 3) throw YAML::Exception(node.Mark(), "xyz and rpy take three numbers each");
  // URDF's convention: roll about x, then pitch about y, then yaw about z, all about fixed axes.
  T.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  return T;
}

/// rad/s^2 (m/s^2): when the description gives none.
constexpr double kDefaultAcceleration = 1.0;

}  // namespace

std::string default_robot_path() { return data_path("models/robots/tiago_like.yaml"); }

tl::expected<RobotDescription, std::string> load_robot(const std::string& yaml_path) {
  const auto fail = [&](const std::string& why) { return tl::make_unexpected(yaml_path + ": " + why); };
  if (!fs::exists(yaml_path)) return tl::make_unexpected(yaml_path + ": no such file");
  try {
    const YAML::Node root = YAML::LoadFile(yaml_path);
    if (!root["urdf"]) return fail("no 'urdf' key (the robot's URDF file)");
    const YAML::Node group = root["planning_group"];
    if (!group || !group["base_link"] || !group["tip_link"]) {
      return fail("'planning_group' needs 'base_link' and 'tip_link'");
    }
    fs::path urdf = root["urdf"].as<std::string>();
    if (urdf.is_relative()) urdf = fs::path(yaml_path).parent_path() / urdf;
    const Eigen::Isometry3d T_tip_tcp = pose_from_yaml(group["tcp"]);
    auto chain = KinematicChain::from_urdf_file(urdf.string(), group["base_link"].as<std::string>(),
                                                group["tip_link"].as<std::string>(), T_tip_tcp);
    if (!chain) return fail(chain.error());
    RobotDescription robot{yaml_path, urdf.string(), std::move(*chain), T_tip_tcp, Eigen::VectorXd(), {}, "", ""};
    fs::path acm = root["allowed_collisions"] ? fs::path(root["allowed_collisions"].as<std::string>())
                                              : fs::path(yaml_path).filename().replace_extension(".acm.yaml");
    if (acm.is_relative()) acm = fs::path(yaml_path).parent_path() / acm;
    robot.allowed_collisions_path = acm.string();
    if (const YAML::Node camera = root["camera_frame"]) {
      robot.camera_frame = camera.as<std::string>();
      const auto head = KinematicChain::from_urdf_file(urdf.string(), robot.chain.base_link(), robot.camera_frame,
                                                       Eigen::Isometry3d::Identity());
      if (!head) return fail("'camera_frame': " + head.error());
    }
    robot.home = robot.chain.middle();
    const auto names = robot.chain.joint_names();
    if (const YAML::Node home = root["home"]) {
      std::map<std::string, double> given = home.as<std::map<std::string, double>>();
      for (size_t i = 0; i < names.size(); ++i) {
        const auto it = given.find(names[i]);
        if (it == given.end()) return fail("'home' has no position for " + names[i]);
        robot.home[static_cast<Eigen::Index>(i)] = it->second;
        given.erase(it);
      }
      if (!given.empty()) return fail("'home' names " + given.begin()->first + ", which is not in the planning group");
      if (!robot.chain.within_limits(robot.home)) return fail("'home' leaves the joint limits of the URDF");
    }
    robot.max_acceleration = Eigen::VectorXd::Constant(robot.chain.dof(), kDefaultAcceleration);
    if (const YAML::Node a = root["max_acceleration"]) {
      if (a.IsScalar()) {
        robot.max_acceleration.setConstant(a.as<double>());
      } else {
        std::map<std::string, double> given = a.as<std::map<std::string, double>>();
        if (given.count("default")) robot.max_acceleration.setConstant(given["default"]);
        given.erase("default");
        for (size_t i = 0; i < names.size(); ++i) {
          if (given.count(names[i])) robot.max_acceleration[static_cast<Eigen::Index>(i)] = given[names[i]];
          given.erase(names[i]);
        }
        if (!given.empty()) {
          return fail("'max_acceleration' names " + given.begin()->first + ", which is not in the planning group");
        }
      }
      if ((robot.max_acceleration.array() <= 0).any()) return fail("'max_acceleration' must be positive");
    }
    return robot;
  } catch (const YAML::Exception& e) {
    return fail(e.what());
  }
}

tl::expected<RobotDescription, std::string> with_base_link(const RobotDescription& robot,
                                                           const std::string& base_link) {
  auto chain = KinematicChain::from_urdf_file(robot.urdf_path, base_link, robot.chain.tip_link(), robot.T_tip_tcp);
  if (!chain) return tl::make_unexpected(chain.error());
  RobotDescription out{robot.yaml_path,  robot.urdf_path,   std::move(*chain),           robot.T_tip_tcp,
                       Eigen::VectorXd(), Eigen::VectorXd(), robot.allowed_collisions_path, robot.camera_frame};
  out.home = out.chain.middle();
  out.max_acceleration = Eigen::VectorXd::Constant(out.chain.dof(), kDefaultAcceleration);
  const auto names = robot.chain.joint_names();
  for (int i = 0; i < out.chain.dof(); ++i) {
    const auto it = std::find(names.begin(), names.end(), out.chain.joints()[static_cast<size_t>(i)].name);
    if (it == names.end()) continue;
    out.home[i] = robot.home[static_cast<Eigen::Index>(it - names.begin())];
    out.max_acceleration[i] = robot.max_acceleration[static_cast<Eigen::Index>(it - names.begin())];
  }
  return out;
}

}  // namespace graspd::kinematics
