// graspd: the grasp-planning daemon. Supervises the workers and owns the public DDS topics.
#include <unistd.h>

#include <algorithm>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "graspd/common/paths.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/inference/gpnet_model.hpp"
#include "graspd/service/child_process.hpp"
#include "graspd/service/daemon.hpp"

int main(int argc, char** argv) {
  CLI::App app{"graspd: 6-DoF grasp planning over DDS.\n"
               "Runs in the foreground, starts graspd-perception, graspd-inference and graspd-planner\n"
               "(found beside this binary) on the same domain, restarts them when they die, and\n"
               "answers every depth frame on 'graspd/v1/depth_frame' with one result on\n"
               "'graspd/v1/grasp_result'. With ros2.enabled in the config (deploy/ros2.yaml) it also\n"
               "reads a ROS 2 depth camera and TF on rt/ topics and publishes geometry_msgs/PoseArray\n"
               "and graspd_msgs/GraspArray (docs/ros2.md). A worker left out of --workers is not started\n"
               "here: one started by hand or by systemd, on any host of the domain, joins by its heartbeats\n"
               "(docs/deploy.md). Several daemons share a domain when each has its own --service name,\n"
               "given to its workers and clients too. Stop it with SIGINT or SIGTERM."};
  graspd::CommonOptions options;
  graspd::add_common_options(app, options);
  std::string workers;
  app.add_option("--workers", workers,
                 "workers started here, comma-separated, or 'none' (default: service.workers of the config, all "
                 "three: perception,inference,planner); the others must join from a host of the domain");
  int inference_workers = 0;
  app.add_option("--inference-workers", inference_workers,
                 "inference processes started here, a pool that shares the requests (default: "
                 "service.inference_workers of the config, 1)")
      ->check(CLI::Range(1, 16));
  CLI11_PARSE(app, argc, argv);
  graspd::setup_logging("graspd", options.log_level);
  graspd::configure_allocator_for_service();
  graspd::install_shutdown_handlers();
  try {
    graspd::Config config = graspd::load_config(options.config_file);
    if (app.count("--workers")) config.service.workers = graspd::parse_worker_list(workers);
    if (app.count("--inference-workers")) config.service.inference_workers = inference_workers;
    graspd::service::WorkerLaunch launch{graspd::executable_dir(), options.config_file, options.domain_id,
                                         options.service, options.log_level};
    spdlog::info("graspd {} on {}, pid {}: {}", graspd::version(), launch.where(), getpid(), config.summary());
    const auto& local = config.service.workers;
    if (std::find(local.begin(), local.end(), "inference") != local.end()) {
      // The model the inference worker will load, checked once here as it will load it: a
      // missing, corrupt or other-gripper model is a start-up error with its reason, not a worker
      // that dies and is restarted forever. (A remote inference worker checks its own at its start.)
      const std::string model = graspd::inference::check_model(config.inference, config.gripper);
      if (!model.empty()) spdlog::info("proposer '{}', model {}", config.inference.proposer, model);
    }
    graspd::dds::Participant participant(options.domain_id, config.dds_xml(), options.service);
    graspd::service::Daemon daemon(participant, config, launch);
    daemon.run();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  spdlog::info("graspd stopped");
  return 0;
}
