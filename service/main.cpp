// graspd: the grasp-planning daemon. Supervises the workers and owns the public DDS topics.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "graspd/common/runtime.hpp"
#include "graspd/inference/proposer.hpp"
#include "graspd/common/paths.hpp"
#include "graspd/service/child_process.hpp"
#include "graspd/service/daemon.hpp"

int main(int argc, char** argv) {
  CLI::App app{"graspd: 6-DoF grasp planning over DDS.\n"
               "Runs in the foreground, starts graspd-perception, graspd-inference and graspd-planner\n"
               "(found beside this binary) on the same domain, restarts them when they die, and\n"
               "answers every depth frame on 'graspd/v1/depth_frame' with one result on\n"
               "'graspd/v1/grasp_result'. With ros2.enabled in the config (deploy/ros2.yaml) it also\n"
               "reads a ROS 2 depth camera and TF on rt/ topics and publishes geometry_msgs/PoseArray\n"
               "and graspd_msgs/GraspArray (docs/ros2.md). Stop it with SIGINT or SIGTERM."};
  graspd::CommonOptions options;
  graspd::add_common_options(app, options);
  CLI11_PARSE(app, argc, argv);
  graspd::setup_logging("graspd", options.log_level);
  graspd::configure_allocator_for_service();
  graspd::install_shutdown_handlers();
  try {
    const graspd::Config config = graspd::load_config(options.config_file);
    spdlog::info("graspd {} on domain {}, pid {}: {}", graspd::version(), options.domain_id, getpid(), config.summary());
    {
      // The proposer the inference worker will build, built once here: a missing, corrupt or
      // other-gripper model is a start-up error with its reason, not a worker that dies and is
      // restarted forever.
      const auto proposer = graspd::inference::make_proposer(config.inference, config.gripper);
      const std::string model = proposer->model();
      if (!model.empty()) spdlog::info("proposer '{}', model {}", proposer->name(), model);
    }
    graspd::dds::Participant participant(options.domain_id, config.dds_xml());
    graspd::service::WorkerLaunch launch{graspd::executable_dir(), options.config_file, options.domain_id,
                                         options.log_level};
    graspd::service::Daemon daemon(participant, config, launch);
    daemon.run();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  spdlog::info("graspd stopped");
  return 0;
}
