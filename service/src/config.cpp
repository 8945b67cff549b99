#include "graspd/service/config.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

#include "graspd/common/config.hpp"
#include "graspd/common/stages.hpp"

#include "graspd/common/config_section.hpp"

namespace graspd {

namespace {

/// What is wrong with a list of workers: unknown or repeated names.
std::vector<std::string> worker_list_problems(const std::vector<std::string>& workers) {
  std::vector<std::string> problems;
  const auto& names = ServiceConfig::worker_names();
  std::set<std::string> seen;
  for (const auto& w : workers) {
    if (std::find(names.begin(), names.end(), w) == names.end()) {
      problems.push_back("unknown worker '" + w + "' (the workers are perception, inference and planner)");
    } else if (!seen.insert(w).second) {
      problems.push_back("'" + w + "' is named twice");
    }
  }
  return problems;
}

}  // namespace

void ServiceConfig::read(ConfigSection& r) {
  r.get("request_timeout_s", request_timeout_s).get("heartbeat_period_s", heartbeat_period_s)
      .get("heartbeat_timeout_s", heartbeat_timeout_s)
      .get("restart_backoff_initial_s", restart_backoff_initial_s)
      .get("restart_backoff_max_s", restart_backoff_max_s)
      .get("stable_after_s", stable_after_s).get("status_period_s", status_period_s)
      .get("max_in_flight", max_in_flight).get("pipeline_depth", pipeline_depth)
      .get("result_history", result_history)
      .get("startup_timeout_s", startup_timeout_s).get("error_log_period_s", error_log_period_s)
      .get("workers", workers).get("inference_workers", inference_workers);
}

std::vector<std::string> ServiceConfig::validate() const {
  std::vector<std::string> e;
  require(e, request_timeout_s > 0, "service.request_timeout_s must be > 0");
  require(e, heartbeat_period_s > 0 && heartbeat_timeout_s > 2 * heartbeat_period_s,
          "service: need heartbeat_timeout_s > 2 * heartbeat_period_s > 0");
  require(e, restart_backoff_initial_s > 0 && restart_backoff_max_s >= restart_backoff_initial_s,
          "service: need 0 < restart_backoff_initial_s <= restart_backoff_max_s");
  require(e, stable_after_s > 0, "service.stable_after_s must be > 0");
  require(e, status_period_s > 0, "service.status_period_s must be > 0");
  require(e, max_in_flight >= 1, "service.max_in_flight must be >= 1");
  require(e, pipeline_depth >= 1 && pipeline_depth <= max_in_flight,
          "service.pipeline_depth must be >= 1 and <= service.max_in_flight");
  require(e, result_history >= 0, "service.result_history must be >= 0 (0 = keep all)");
  require(e, startup_timeout_s >= heartbeat_timeout_s, "service.startup_timeout_s must be >= heartbeat_timeout_s");
  require(e, error_log_period_s >= 0, "service.error_log_period_s must be >= 0");
  for (const auto& problem : worker_list_problems(workers)) e.push_back("service.workers: " + problem);
  require(e, inference_workers >= 1 && inference_workers <= 16, "service.inference_workers must be in [1, 16]");
  return e;
}

const std::vector<std::string>& ServiceConfig::worker_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (Worker w : kWorkers) out.push_back(to_string(w));
    return out;
  }();
  return names;
}

std::vector<std::string> parse_worker_list(const std::string& text) {
  std::vector<std::string> out;
  std::string trimmed = text;
  trimmed.erase(std::remove_if(trimmed.begin(), trimmed.end(), [](unsigned char c) { return std::isspace(c); }),
                trimmed.end());
  if (trimmed.empty() || trimmed == "none") return out;
  std::stringstream items(trimmed);
  for (std::string item; std::getline(items, item, ',');) {
    if (item.empty()) throw ConfigError("--workers '" + text + "': an empty name between commas");
    out.push_back(item);
  }
  const auto problems = worker_list_problems(out);
  if (!problems.empty()) throw ConfigError("--workers '" + text + "': " + problems.front());
  return out;
}

void ServiceConfig::summarize(ConfigSummary& s) const {
  s.emit("request_timeout_s", request_timeout_s);
  s.emit("heartbeat_timeout_s", heartbeat_timeout_s);
  s.emit("max_in_flight", max_in_flight);
  s.emit("pipeline_depth", pipeline_depth);
  s.emit("result_history", result_history);
  if (workers != worker_names()) {
    std::string local;
    for (const auto& w : workers) local += (local.empty() ? "" : ",") + w;
    s.emit("workers", local.empty() ? std::string("none") : local);
  }
  if (inference_workers != 1) s.emit("inference_workers", inference_workers);
}

}  // namespace graspd
