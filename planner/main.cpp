// graspd-planner: collision checks and ranks grasp candidates against the collision map.
#include "graspd/common/worker_main.hpp"
#include "graspd/planner/planner_node.hpp"

int main(int argc, char** argv) {
  return graspd::run_worker_main<graspd::planner::PlannerNode>(
      argc, argv, "planner",
      "graspd-planner: the planner worker of graspd (started by graspd, or by hand on any\n"
      "host of its domain when graspd leaves it out of --workers; give it graspd's --domain and\n"
      "--service: docs/deploy.md).\n"
      "Checks every grasp candidate's gripper at the grasp, along the approach and the lift\n"
      "against the OctoMap of the scene, ranks the clear ones and publishes the result.");
}
