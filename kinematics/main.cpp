// graspd-robot: reads a robot description as graspd will (URDF + YAML), prints its planning group,
// joint limits and home TCP, and computes (or reads) the allowed-collision matrix cached beside it.
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "graspd/common/runtime.hpp"
#include "graspd/kinematics/robot_geometry.hpp"

int main(int argc, char** argv) {
  CLI::App app{"graspd-robot: check a robot description (URDF + YAML) the way graspd reads it, and compute its\n"
               "allowed-collision matrix (cached beside it)."};
  app.set_version_flag("--version", std::string("graspd ") + graspd::version());
  std::string path = graspd::kinematics::default_robot_path();
  int samples = 10000;
  bool recompute = false;
  app.add_option("robot", path, "robot description YAML (default: the shipped TIAGo-like robot)");
  app.add_option("--samples", samples, "random configurations for the allowed-collision matrix")
      ->check(CLI::PositiveNumber);
  app.add_flag("--recompute", recompute, "compute the matrix again even when the cache matches the URDF");
  CLI11_PARSE(app, argc, argv);
  graspd::setup_logging("robot", "info");

  const auto robot = graspd::kinematics::load_robot(path);
  if (!robot) {
    spdlog::error("{}", robot.error());
    return 1;
  }
  const auto& chain = robot->chain;
  std::cout << fmt::format("{}: {} -> {}, {} joints, URDF {}\n", path, chain.base_link(), chain.tip_link(),
                           chain.dof(), robot->urdf_path);
  for (int i = 0; i < chain.dof(); ++i) {
    const auto& j = chain.joints()[static_cast<size_t>(i)];
    std::cout << fmt::format("  {:<18} {:<10} [{:+.4f}, {:+.4f}] home {:+.4f}, max velocity {}\n", j.name,
                             j.type == graspd::kinematics::Joint::Type::Prismatic ? "prismatic" : "revolute", j.lower,
                             j.upper, robot->home[i], j.max_velocity);
  }
  const Eigen::Vector3d p = chain.forward(robot->home).translation();
  std::cout << fmt::format("  TCP at home: ({:.3f}, {:.3f}, {:.3f}) m; reach bound {:.3f} m from ({:.3f}, {:.3f}, "
                           "{:.3f})\n",
                           p.x(), p.y(), p.z(), chain.reach(), chain.root().x(), chain.root().y(), chain.root().z());

  auto geometry = graspd::kinematics::RobotGeometry::load(*robot);
  if (!geometry) {
    spdlog::error("{}", geometry.error());
    return 1;
  }
  if (recompute) std::filesystem::remove(robot->allowed_collisions_path);
  const auto allowed =
      graspd::kinematics::cached_allowed_collisions(*geometry, *robot, robot->allowed_collisions_path, samples);
  if (!allowed) {
    spdlog::error("{}", allowed.error());
    return 1;
  }
  std::map<std::string, int> by_reason;
  for (const auto& [pair, reason] : allowed->pairs) ++by_reason[graspd::kinematics::to_string(reason)];
  const size_t n = geometry->links().size();
  std::cout << fmt::format("  {} links with collision shapes, {} pairs: {} not checked ({} adjacent, {} touching at "
                           "home, {} always touching, {} never within 15 cm in {} samples), {} checked\n",
                           n, n * (n - 1) / 2, allowed->pairs.size(), by_reason["adjacent"], by_reason["default"],
                           by_reason["always"], by_reason["never"], allowed->samples,
                           n * (n - 1) / 2 - allowed->pairs.size())
            << "  allowed collisions: " << robot->allowed_collisions_path << "\n";
  if (const auto hit = geometry->self_collision(robot->home, *allowed)) {
    spdlog::error("the home posture collides with itself: {} and {}", hit->first, hit->second);
    return 1;
  }
  return 0;
}
