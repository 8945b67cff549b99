// graspd-perception: validates, averages and range-clips depth frames and builds the collision map.
#include "graspd/common/worker_main.hpp"
#include "graspd/perception/perception_node.hpp"

int main(int argc, char** argv) {
  return graspd::run_worker_main<graspd::perception::PerceptionNode>(
      argc, argv, "perception",
      "graspd-perception: the perception worker of graspd (started by graspd, or by hand on any\n"
      "host of its domain when graspd leaves it out of --workers; give it graspd's --domain and\n"
      "--service: docs/deploy.md).\n"
      "Validates every depth frame, converts it to metres, averages frames of a stream,\n"
      "clips the depth range and publishes the prepared frame and an OctoMap.");
}
