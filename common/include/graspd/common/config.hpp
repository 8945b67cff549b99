#pragma once
/// @file
/// The configuration's common parts: its error, the gripper (the model every component checks
/// grasps with) and the DDS section. The other sections live beside their components, the whole in
/// graspd/config/config.hpp.

#include <stdexcept>
#include <string>
#include <vector>

namespace graspd {

class ConfigSection;
class ConfigSummary;

/// A configuration file could not be read or holds invalid values (start-up error).
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parallel-jaw gripper geometry (PAL-like default; docs/architecture.md "The gripper model"). Grasp frame: x closing,
/// z approach, origin at the TCP between the finger pads.
struct GripperConfig {
  double max_opening = 0.08;       ///< m, PAL gripper stroke
  /// m, the opening it approaches, closes from and retreats with; 0 = fully open (max_opening),
  /// as in the thesis. Smaller fits between clutter, but a grasp wider than it cannot be taken.
  double pregrasp_opening = 0;
  double finger_length = 0.05;     ///< m along z
  double finger_thickness = 0.01;  ///< m along x
  double finger_width = 0.02;      ///< m along y
  double fingertip_offset = 0.01;  ///< m the fingertips reach past the TCP along +z
  double palm_depth = 0.03;        ///< m along z, behind the finger roots
  double palm_width = 0.05;        ///< m along y
  double pregrasp_offset = 0.10;   ///< m back along -z (thesis simulations)
  double lift_height = 0.07;       ///< m, vertical lift after closing (thesis §5.4)
  double close_force = 5.0;        ///< N, force limit while closing
  double min_closed_width = 0.004; ///< m, fingers closer than this = nothing grasped

  /// Reads the `gripper:` section over the defaults (load_config; unknown keys are errors).
  void read(ConfigSection& section);
  std::vector<std::string> validate() const;
  /// Its part of the start-up log line (Config::summary).
  void summarize(ConfigSummary& summary) const;
};

struct DdsConfig {
  std::string config_file;  ///< Cyclone XML; empty = deploy/cyclonedds.xml built in
};

}  // namespace graspd
