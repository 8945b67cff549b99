#pragma once
/// @file
/// graspd's configuration: one YAML file, one section per component, every value defaulted to
/// the thesis value (Konrad 2023) or a measured one, and validated before anything starts. Each
/// section's type lives beside its component (perception/config.hpp, ...); this is the whole.

#include <string>
#include <vector>

#include "graspd/common/config.hpp"
#include "graspd/inference/config.hpp"
#include "graspd/perception/config.hpp"
#include "graspd/planner/config.hpp"
#include "graspd/ros2/config.hpp"
#include "graspd/service/config.hpp"

namespace graspd {

/// The whole configuration.
struct Config {
  DdsConfig dds;
  GripperConfig gripper;
  PerceptionConfig perception;
  InferenceConfig inference;
  PlannerConfig planner;
  ServiceConfig service;
  Ros2Config ros2;

  /// Every problem found, one message each; empty when valid.
  std::vector<std::string> validate() const;
  /// The effective configuration as one-line YAML (flow style) for the start-up log.
  std::string summary() const;
  /// The Cyclone XML text this configuration selects: dds.config_file's, else none when
  /// CYCLONEDDS_URI is set (Cyclone reads it), else the built-in one (deploy/cyclonedds.xml).
  std::string dds_xml() const;
};

/// Loads a YAML file over the defaults (empty path = defaults) and validates it.
/// @throws ConfigError naming the file, the key and the problem
Config load_config(const std::string& path);

}  // namespace graspd
