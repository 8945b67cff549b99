#include "graspd/planner/ompl_comparison.hpp"

#include <stdexcept>

#include <ompl/tools/benchmark/Benchmark.h>

#include "ompl_setup.hpp"

namespace graspd::planner {

std::vector<PlannerRuns> compare_planners(const ArmCollisionWorld& world, const Eigen::VectorXd& start,
                                          const Eigen::VectorXd& goal, const std::vector<std::string>& planners,
                                          int runs, double max_time_s, const std::string& log_path) {
  internal::route_ompl_messages();
  const auto setup = internal::joint_space_setup(world, start, goal, "RRTConnect");
  ompl::tools::Benchmark benchmark(*setup, "graspd arm: start to pre-grasp posture");
  for (const std::string& name : planners) {
    auto planner = internal::make_planner(name, setup->getSpaceInformation());
    if (!planner) throw std::invalid_argument("'" + name + "' is not an OMPL planner graspd knows");
    benchmark.addPlanner(planner);
  }
  ompl::tools::Benchmark::Request request(max_time_s, 4096.0, static_cast<unsigned>(runs));
  request.displayProgress = false;
  request.saveConsoleOutput = false;
  request.simplify = false;
  benchmark.benchmark(request);
  if (!log_path.empty()) benchmark.saveResultsToFile(log_path.c_str());

  std::vector<PlannerRuns> out;
  for (const auto& experiment : benchmark.getRecordedExperimentData().planners) {
    PlannerRuns r;
    r.planner = experiment.name.substr(experiment.name.rfind('_') + 1);  // "geometric_RRTConnect"
    for (const auto& run : experiment.runs) {
      ++r.runs;
      const auto solved = run.find("solved BOOLEAN");
      const bool ok = solved != run.end() && solved->second == "1";
      const auto exact = run.find("approximate solution BOOLEAN");
      const bool approximate = exact != run.end() && exact->second == "1";
      r.solved += ok && !approximate;
      const auto time = run.find("time REAL");
      r.times_s.push_back(time != run.end() ? std::stod(time->second) : max_time_s);
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace graspd::planner
