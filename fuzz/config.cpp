/// @file
/// graspd's YAML configuration file (every process reads one with --config): any text either
/// loads into a valid configuration or is refused with a ConfigError that says why; nothing else
/// may escape (another exception would end the process without a useful message).

#include <cstddef>
#include <cstdint>

#include "harness.hpp"
#include "graspd/config/config.hpp"
#include "scratch_file.hpp"

GRASPD_FUZZ_HARNESS(config) {
  static const graspd::fuzz::ScratchDir dir;
  const std::string path = dir.write("graspd.yaml", data, size);
  try {
    const graspd::Config config = graspd::load_config(path);
    (void)config.summary();
    ++graspd::fuzz::accepted;
  } catch (const graspd::ConfigError&) {
  }
  return 0;
}
