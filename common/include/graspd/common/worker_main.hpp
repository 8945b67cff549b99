#pragma once
/// @file
/// The body of every worker executable: options, logging, signals, config, participant, run.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "graspd/common/dds.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/config/config.hpp"

namespace graspd {

/// Parses the common options, then builds Node(participant, config) and runs it until SIGINT or
/// SIGTERM. Returns the process exit code (2 on a configuration or start-up error).
template <class Node>
int run_worker_main(int argc, char** argv, const std::string& name, const std::string& description) {
  CLI::App app{description};
  CommonOptions options;
  add_common_options(app, options);
  CLI11_PARSE(app, argc, argv);
  setup_logging(name, options.log_level);
  configure_allocator_for_service();
  install_shutdown_handlers();
  try {
    const Config config = load_config(options.config_file);
    dds::Participant participant(options.domain_id, config.dds_xml(), options.service);
    spdlog::info("graspd-{} {} on {}, pid {}: {}", name, version(), participant.where(), getpid(), config.summary());
    Node node(participant, config);
    node.run();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}

}  // namespace graspd
