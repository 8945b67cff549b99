#include "graspd/bench/ik_benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <random>
#include <stdexcept>
#include <vector>

#include "graspd/kinematics/ik.hpp"
#include "graspd/kinematics/robot.hpp"

namespace graspd::bench {

nlohmann::json run_ik_benchmark(const IkBenchmarkOptions& o) {
  auto robot = kinematics::load_robot(o.robot);
  if (robot && !o.base_link.empty()) robot = kinematics::with_base_link(*robot, o.base_link);
  if (!robot) throw std::runtime_error(robot.error());
  const kinematics::KinematicChain& chain = robot->chain;
  kinematics::IkOptions ik_options;
  ik_options.time_budget_s = o.time_budget_s;
  ik_options.position_tolerance = o.tolerance;
  ik_options.orientation_tolerance = o.tolerance;
  kinematics::IkSolver ik(chain, ik_options, o.seed);
  std::mt19937_64 sampler(o.seed + 1);  // the poses do not depend on the solver's draws
  const Eigen::VectorXd seed = chain.middle();

  std::vector<double> ms;
  ms.reserve(static_cast<size_t>(o.poses));
  int solved = 0, out_of_reach = 0, no_solution = 0;
  long attempts = 0;
  for (int k = 0; k < o.poses; ++k) {
    const Eigen::Isometry3d target = chain.forward(kinematics::random_configuration(chain, sampler));
    const auto start = std::chrono::steady_clock::now();
    const kinematics::IkResult r = ik.solve(target, seed);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    attempts += r.attempts;
    switch (r.status) {
      case kinematics::IkResult::Status::Solved: ++solved; break;
      case kinematics::IkResult::Status::OutOfReach: ++out_of_reach; break;
      case kinematics::IkResult::Status::NoSolution: ++no_solution; break;
    }
  }
  double mean = 0;
  for (double t : ms) mean += t;
  mean /= static_cast<double>(std::max<size_t>(1, ms.size()));
  std::sort(ms.begin(), ms.end());
  const auto at = [&](double p) {
    return ms.empty() ? 0.0 : ms[static_cast<size_t>(p * static_cast<double>(ms.size() - 1))];
  };
  return {{"robot", o.robot},
          {"chain", chain.base_link() + " -> " + chain.tip_link()},
          {"dof", chain.dof()},
          {"poses", o.poses},
          {"time_budget_ms", o.time_budget_s * 1e3},
          {"tolerance", o.tolerance},
          {"solved", solved},
          {"success_rate", o.poses > 0 ? static_cast<double>(solved) / o.poses : 0.0},
          {"out_of_reach", out_of_reach},
          {"no_solution", no_solution},
          {"attempts_mean", o.poses > 0 ? static_cast<double>(attempts) / o.poses : 0.0},
          {"time_ms", {{"mean", mean}, {"p50", at(0.5)}, {"p99", at(0.99)}, {"max", ms.empty() ? 0.0 : ms.back()}}}};
}

}  // namespace graspd::bench
