#pragma once
/// @file
/// What every graspd executable shares: version, logging set-up, SIGINT/SIGTERM handling and the
/// common command-line options.

#include <atomic>
#include <cstdint>
#include <string>

namespace CLI {
class App;
}

namespace graspd {

/// graspd's version (from CMake's project version).
const char* version();

/// Options every graspd process takes.
struct CommonOptions {
  std::string config_file;     ///< --config
  uint32_t domain_id = 0;      ///< --domain
  std::string log_level = "info";
};

/// Adds --config, --domain and --log-level to an app.
void add_common_options(CLI::App& app, CommonOptions& options);

/// Sets the process-wide logger: "[time] [name] [level] message" on stderr.
void setup_logging(const std::string& process_name, const std::string& level);

/// A duration for a person to read in a progress line: "42s", "3m07s", "1h05m"; "?" when not finite.
std::string duration_text(double seconds);

/// Installs SIGINT/SIGTERM handlers that set a flag (and ignores SIGPIPE).
void install_shutdown_handlers();
/// True once SIGINT or SIGTERM arrived.
bool shutdown_requested();
/// The signal that requested shutdown (0 when none).
int shutdown_signal();

}  // namespace graspd
