#pragma once
/// @file
/// What every graspd executable shares: version, logging set-up, SIGINT/SIGTERM handling and the
/// common command-line options.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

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
  std::string service;         ///< --service: the service name, "" for the unnamed one (dds::Scope)
  std::string log_level = "info";
};

/// Adds --config, --domain, --service and --log-level to an app.
void add_common_options(CLI::App& app, CommonOptions& options);

/// Why `name` cannot be a service name ("" when it can): 1 to 64 letters, digits, '-', '_' and
/// '.', so that it never is a DDS partition wildcard ('*', '?', '[').
std::string service_name_error(const std::string& name);

/// Adds --service to an app (or a subcommand), checked as a service name, stored in `service`.
void add_service_option(CLI::App& app, std::string& service);

/// Where a process serves, for messages: "domain 7", or "domain 7, service robot-a".
std::string place_text(uint32_t domain_id, const std::string& service);

/// The arguments that put a graspd process there: --domain 7, and --service robot-a when named.
std::vector<std::string> place_args(uint32_t domain_id, const std::string& service);

/// Sets the process-wide logger: "[time] [name] [level] message" on stderr.
void setup_logging(const std::string& process_name, const std::string& level);

/// This machine's host name (gethostname), as workers and the daemon report it; "localhost" when
/// it cannot be read.
std::string host_name();

/// A duration for a person to read in a progress line: "42s", "3m07s", "1h05m"; "?" when not finite.
std::string duration_text(double seconds);

/// glibc's allocator set for a process that serves frames for days (the daemon and its workers):
/// every buffer below 32 MiB comes from the heap (a fixed mmap threshold), the heap is given back
/// only above 256 MiB free, and at most two arenas. A frame's buffers (600 KB depth, 1.2 MB in
/// metres, the map's bytes) are then the same heap memory frame after frame. With each of them its
/// own mapping, or the heap trimmed after each frame, every frame touches its buffers' pages anew,
/// and on a virtual machine's page faults that cost most of the end to end (docs/reliability.md
/// "Soak"). Resident memory then is the heap's peak and stays there. Left alone when the user set
/// GLIBC_TUNABLES.
void configure_allocator_for_service();

/// Installs SIGINT/SIGTERM handlers that set a flag (and ignores SIGPIPE).
void install_shutdown_handlers();
/// True once SIGINT or SIGTERM arrived.
bool shutdown_requested();
/// The signal that requested shutdown (0 when none).
int shutdown_signal();

}  // namespace graspd
