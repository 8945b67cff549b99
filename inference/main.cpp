// graspd-inference: proposes grasps on prepared depth frames.
#include "graspd/common/worker_main.hpp"
#include "graspd/inference/inference_node.hpp"

int main(int argc, char** argv) {
  return graspd::run_worker_main<graspd::inference::InferenceNode>(
      argc, argv, "inference",
      "graspd-inference: the inference worker of graspd (started by graspd, or by hand on any\n"
      "host of its domain when graspd leaves it out of --workers; give it graspd's --domain and\n"
      "--service: docs/deploy.md).\n"
      "Runs the configured proposer (GP-net, the analytic antipodal sampler, or the random floor) on\n"
      "every prepared frame and publishes its grasp candidates in the camera and base frames.");
}
