#include "graspd/common/runtime.hpp"

#include <cmath>
#include <csignal>
#include <cstdlib>

#include <malloc.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "graspd_version.hpp"  // generated

namespace graspd {
namespace {
std::atomic<int> g_signal{0};
void on_signal(int sig) { g_signal.store(sig); }
}  // namespace

const char* version() { return kGraspdVersion; }

void add_common_options(CLI::App& app, CommonOptions& options) {
  app.add_option("--config", options.config_file, "YAML configuration file (default: built-in defaults)")
      ->check(CLI::ExistingFile);
  app.add_option("--domain", options.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  add_service_option(app, options.service);
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.set_version_flag("--version", std::string("graspd ") + kGraspdVersion);
}

std::string service_name_error(const std::string& name) {
  constexpr size_t kMaxLength = 64;
  if (name.empty()) return "a service name may not be empty";
  if (name.size() > kMaxLength) return "a service name has at most " + std::to_string(kMaxLength) + " characters";
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                    c == '_' || c == '.';
    if (!ok) return "a service name has only letters, digits, '-', '_' and '.' (\"" + name + "\" does not)";
  }
  return "";
}

void add_service_option(CLI::App& app, std::string& service) {
  app.add_option("--service", service,
                 "service name, for several graspd daemons on one domain: a daemon, its workers and its "
                 "clients take the same one (default, or empty: the unnamed service)")
      ->check([](const std::string& name) { return name.empty() ? std::string() : service_name_error(name); });
}

std::string place_text(uint32_t domain_id, const std::string& service) {
  return "domain " + std::to_string(domain_id) + (service.empty() ? "" : ", service " + service);
}

std::vector<std::string> place_args(uint32_t domain_id, const std::string& service) {
  std::vector<std::string> args{"--domain", std::to_string(domain_id)};
  if (!service.empty()) args.insert(args.end(), {"--service", service});
  return args;
}

void setup_logging(const std::string& process_name, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(process_name);
  logger->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
}

void configure_allocator_for_service() {
  if (std::getenv("GLIBC_TUNABLES") != nullptr) return;
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_ARENA_MAX, 2);
}

void install_shutdown_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

bool shutdown_requested() { return g_signal.load() != 0; }
int shutdown_signal() { return g_signal.load(); }

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) != 0 || name[0] == '\0') return "localhost";
  return name;
}

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  const long t = std::lround(seconds);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, t / 60 % 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

}  // namespace graspd
