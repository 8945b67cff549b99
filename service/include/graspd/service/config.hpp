#pragma once
/// @file
/// The daemon's configuration: the `service:` section of graspd's YAML (timeouts, heartbeats,
/// restarts, admission, the workers it starts).

#include <string>
#include <vector>

namespace graspd {

class ConfigSection;
class ConfigSummary;

struct ServiceConfig {
  double request_timeout_s = 10.0;       ///< a request unanswered this long gets a timeout error
  double heartbeat_period_s = 0.25;      ///< workers publish a heartbeat this often
  double heartbeat_timeout_s = 3.0;      ///< silent this long = hung, killed and restarted
  double startup_timeout_s = 20.0;       ///< a started worker's first heartbeat may take this long
  double restart_backoff_initial_s = 0.2;
  double restart_backoff_max_s = 5.0;
  double stable_after_s = 10.0;          ///< running this long resets the back-off
  double status_period_s = 1.0;
  /// Requests graspd holds at once, waiting or in the pipeline; a new one beyond is refused
  /// "unavailable" (a newer frame of a stream with one waiting replaces it instead: "skipped").
  int max_in_flight = 64;
  /// Requests handed to the workers and not yet answered, per running inference worker; the others
  /// wait in the daemon, at most one per stream (docs/service.md "Overload").
  int pipeline_depth = 2;
  /// Results kept for a client that has not acknowledged them (graspd/v1/grasp_result writer,
  /// KEEP_LAST): a client that stops reading loses its oldest results instead of blocking the
  /// answers to everyone else. 0 = KEEP_ALL: a stopped client blocks each write for 1 s, then the
  /// write fails (logged and counted in the DeliveryStatus) and its answer is lost for all.
  int result_history = 256;
  double error_log_period_s = 5.0;       ///< the same kind of DDS write error, or a skipped frame, is logged at most this often
  /// The workers the daemon starts (and restarts) on its own host; each one left out must join
  /// from elsewhere on the domain: started by hand or by systemd, on this host or another
  /// (docs/deploy.md "Workers on other hosts"). `graspd --workers` overrides it.
  std::vector<std::string> workers = worker_names();
  /// Inference worker processes started here when `workers` has inference: a pool that shares the
  /// requests, least-loaded first (docs/deploy.md "A pool of inference workers"). Left out of
  /// `workers`, any number join from elsewhere. `graspd --inference-workers` overrides it.
  int inference_workers = 1;

  /// perception, inference and planner: the workers in pipeline order.
  static const std::vector<std::string>& worker_names();
  /// Reads its section of the YAML over the defaults (load_config; unknown keys are errors).
  void read(ConfigSection& section);
  /// Its part of the start-up log line (Config::summary).
  void summarize(ConfigSummary& summary) const;
  std::vector<std::string> validate() const;
};

/// A worker list as `graspd --workers` takes it: names separated by commas ("perception,planner"),
/// or "none" (or nothing) for none.
/// @throws ConfigError naming an unknown or repeated worker
std::vector<std::string> parse_worker_list(const std::string& text);

}  // namespace graspd
