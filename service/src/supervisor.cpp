#include "graspd/service/supervisor.hpp"

#include <algorithm>
#include <csignal>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "graspd/common/runtime.hpp"

namespace graspd::service {

using Seconds = std::chrono::duration<double>;

std::string WorkerLaunch::where() const { return place_text(domain_id, service); }

std::vector<std::string> WorkerLaunch::place_args() const { return graspd::place_args(domain_id, service); }

const char* to_string(WorkerState state) {
  switch (state) {
    case WorkerState::Stopped: return "stopped";
    case WorkerState::Starting: return "starting";
    case WorkerState::Running: return "running";
    case WorkerState::Restarting: return "restarting";
  }
  return "unknown";
}

Supervisor::Supervisor(const ServiceConfig& config, WorkerLaunch launch, std::string this_host, WorkerFailed failed)
    : config_(config), launch_(std::move(launch)), this_host_(std::move(this_host)), failed_(std::move(failed)) {
  for (const auto& name : ServiceConfig::worker_names()) {
    const bool here = std::find(config_.workers.begin(), config_.workers.end(), name) != config_.workers.end();
    // A stage left out gets one slot that waits for a worker to join (inference: more join).
    const int slots = here && stage_of(name) == Stage::Inference ? config_.inference_workers : 1;
    for (int i = 0; i < slots; ++i) workers_.push_back(make_slot(name, here));
  }
}

WorkerSlot Supervisor::make_slot(const std::string& name, bool local) const {
  WorkerSlot w;
  w.name = name;
  w.stage = stage_of(name);
  w.local = local;
  w.backoff_s = config_.restart_backoff_initial_s;
  return w;
}

void Supervisor::start(Clock::time_point now) {
  std::string remote;
  for (auto& w : workers_) {
    if (w.local) {
      spawn(w, now);
    } else {
      remote += (remote.empty() ? "" : ", ") + w.name;
    }
  }
  if (!remote.empty()) {
    spdlog::info("not started here (service.workers): {}; graspd is ready once each has joined from a host of {}",
                 remote, launch_.where());
  }
}

void Supervisor::spawn(WorkerSlot& w, Clock::time_point now) {
  std::vector<std::string> args = launch_.place_args();
  args.insert(args.end(), {"--log-level", launch_.log_level});
  if (!launch_.config_file.empty()) {
    args.push_back("--config");
    args.push_back(launch_.config_file);
  }
  const std::string path = launch_.directory + "/graspd-" + w.name;
  // Under DDS Security each worker authenticates as itself (deploy/secure/, docs/security.md).
  w.process = std::make_unique<ChildProcess>(path, args, std::vector<std::string>{"GRASPD_IDENTITY=" + w.name});
  w.state = WorkerState::Starting;
  w.started = now;
  w.last_heartbeat = now;
  w.connected = false;
  w.heard = false;
  spdlog::info("started {} (pid {})", path, w.process->pid());
}

void Supervisor::on_death(WorkerSlot& w, const std::string& how, Clock::time_point now) {
  spdlog::error("worker {} (pid {}) {}; restarting in {:.1f} s", w.name, w.process->pid(), how, w.backoff_s);
  failed_(w, how);
  w.process.reset();
  w.instance = 0;
  w.heard = false;
  w.state = WorkerState::Restarting;
  w.connected = false;
  w.restart_at = now + std::chrono::duration_cast<Clock::duration>(Seconds(w.backoff_s));
  w.backoff_s = std::min(2 * w.backoff_s, config_.restart_backoff_max_s);
}

/// A remote worker whose heartbeats stopped: its requests are answered, and the stage waits for a
/// worker to join (it may be this one again, once its heartbeats come back).
void Supervisor::on_lost(WorkerSlot& w) {
  const std::string how =
      fmt::format("on {} (pid {}) sent no heartbeat for {:.1f} s", w.host, w.pid, config_.heartbeat_timeout_s);
  spdlog::error("worker {} {}: lost; graspd did not start it and does not restart it: waiting for a worker {} to "
                "join on {}",
                w.name, how, w.name, launch_.where());
  failed_(w, how);
  w.pid = 0;
  w.instance = 0;
  w.lost = true;
  w.heard = false;
  w.connected = false;
  w.state = WorkerState::Stopped;
}

void Supervisor::supervise(Clock::time_point now) {
  for (auto& w : workers_) {
    if (!w.local) {
      if (w.pid != 0 && now - w.last_heartbeat > Seconds(config_.heartbeat_timeout_s)) on_lost(w);
      continue;
    }
    if (w.process) {
      if (auto how = w.process->poll()) {
        on_death(w, *how, now);
        continue;
      }
      // A starting worker has until its first heartbeat service.startup_timeout_s (it loads its
      // configuration, joins the domain, matches its topics); a running one
      // service.heartbeat_timeout_s between heartbeats.
      const bool starting = w.state == WorkerState::Starting && w.last_heartbeat == w.started;
      const double limit = starting ? config_.startup_timeout_s : config_.heartbeat_timeout_s;
      if (now - w.last_heartbeat > Seconds(limit)) {
        spdlog::error("worker {} sent no heartbeat for {:.1f} s{}: killing it", w.name, limit,
                      starting ? " since it was started" : "");
        w.process->signal(SIGKILL);
        continue;  // reaped and restarted on the next pass
      }
      if (w.state == WorkerState::Running && now - w.started > Seconds(config_.stable_after_s)) {
        w.backoff_s = config_.restart_backoff_initial_s;
      }
    } else if (w.state == WorkerState::Restarting && now >= w.restart_at) {
      ++w.restarts;
      spawn(w, now);
    }
  }
}

/// The slot a heartbeat belongs to: the local child of that pid, the remote worker of that
/// instance, or, for a process not yet in the service, the slot it joins. A process joins only a
/// stage left out of service.workers: a free slot of it (none joined, or the one there was lost),
/// or for inference a new one of the pool. Null for a heartbeat graspd does not use.
WorkerSlot* Supervisor::slot_of(const WorkerHeartbeat& h, Clock::time_point now) {
  bool stage_is_remote = false;
  WorkerSlot* free_slot = nullptr;
  const WorkerSlot* serving_slot = nullptr;
  for (auto& w : workers_) {
    if (w.name != h.worker) continue;
    if (w.local && w.process && w.process->pid() == h.pid && h.host == this_host_) return &w;
    if (w.local) continue;
    stage_is_remote = true;
    if (w.pid != 0 && w.instance == h.instance) return &w;
    if (w.pid == 0 && !free_slot) free_slot = &w;
    if (w.pid != 0) serving_slot = &w;
  }
  if (!stage_is_remote) return nullptr;  // a stage started here takes no other process
  if (!free_slot && stage_of(h.worker) == Stage::Inference) {
    // A pool member more: after the last inference slot, so that the status lists them together.
    auto last = std::find_if(workers_.rbegin(), workers_.rend(),
                             [](const WorkerSlot& w) { return w.stage == Stage::Inference; });
    free_slot = &*workers_.insert(last.base(), make_slot(h.worker, false));
  }
  if (!free_slot) {
    uint64_t held_back = 0;
    if (extra_worker_log_.allow(now, Seconds(config_.error_log_period_s), held_back)) {
      spdlog::warn("a second worker {} on {} (pid {}) sends heartbeats while the one on {} (pid {}) serves: it is "
                   "ignored until that one's heartbeats stop, but it reads that stage's frames too; run one "
                   "{} worker ({} more since the last warning)",
                   h.worker, h.host, h.pid, serving_slot->host, serving_slot->pid, h.worker, held_back);
    }
    return nullptr;
  }
  WorkerSlot& w = *free_slot;
  spdlog::info("worker {} joined from {} (pid {}){}", h.worker, h.host, h.pid, w.lost ? ", replacing one lost" : "");
  w.pid = h.pid;
  w.host = h.host;
  w.instance = h.instance;
  w.lost = false;
  w.connected = false;
  w.state = WorkerState::Starting;
  w.started = now;
  return &w;
}

void Supervisor::on_heartbeat(const WorkerHeartbeat& h, Clock::time_point now) {
  WorkerSlot* slot = slot_of(h, now);
  if (!slot) return;
  WorkerSlot& w = *slot;
  w.heard = true;
  w.instance = h.instance;
  w.last_heartbeat = now;
  w.connected = h.connected;
  w.served = h.frames_served;
  w.errors = h.errors;
  w.p50 = h.latency_p50_ms;
  w.p99 = h.latency_p99_ms;
  if (w.stage == Stage::Inference) {
    proposer_ = h.proposer;
    model_ = h.model;
  }
  if (w.state == WorkerState::Starting && h.connected) {
    w.state = WorkerState::Running;
    if (w.local) {
      spdlog::info("worker {} (pid {}) is running", w.name, h.pid);
    } else {
      spdlog::info("worker {} on {} (pid {}) is running", w.name, h.host, h.pid);
    }
  }
}

void Supervisor::stop() {
  for (auto& w : workers_) {
    if (w.process) {
      spdlog::info("worker {} (pid {}) {}", w.name, w.process->pid(), w.process->stop(kStopGrace));
      w.process.reset();
    } else if (!w.local && w.pid != 0) {
      spdlog::info("worker {} on {} (pid {}) was not started here: it keeps running", w.name, w.host, w.pid);
    }
    w.state = WorkerState::Stopped;
  }
}

std::string Supervisor::why_not_serving(const WorkerSlot& w) const {
  if (!w.local && w.pid == 0) {
    return "worker " + w.name + (w.lost ? " on " + w.host + " was lost" : " has not joined") +
           ": graspd does not start it (service.workers); start graspd-" + w.name + " " +
           fmt::format("{}", fmt::join(launch_.place_args(), " ")) + " on a host of the domain";
  }
  if (w.state != WorkerState::Running) return "worker " + w.name + " is " + to_string(w.state);
  if (!w.connected) return "worker " + w.name + " is not connected yet";
  return "";
}

std::string Supervisor::not_ready_reason() const {
  for (const auto& name : ServiceConfig::worker_names()) {
    std::string first_reason;
    bool served = false;
    for (const auto& w : workers_) {
      if (w.name != name) continue;
      served = served || w.serving();
      if (first_reason.empty()) first_reason = why_not_serving(w);
    }
    if (!served) return first_reason;
  }
  return "";
}

size_t Supervisor::inference_serving() const {
  return static_cast<size_t>(
      std::count_if(workers_.begin(), workers_.end(), [](const WorkerSlot& w) { return w.assignable(); }));
}

WorkerSlot* Supervisor::assign_inference(const std::function<size_t(uint64_t instance)>& load, Clock::time_point now) {
  WorkerSlot* best = nullptr;
  size_t best_load = 0;
  for (auto& w : workers_) {
    if (!w.assignable()) continue;
    const size_t l = load(w.instance);
    if (!best || l < best_load || (l == best_load && w.last_assigned < best->last_assigned)) {
      best = &w;
      best_load = l;
    }
  }
  if (best) best->last_assigned = now;
  return best;
}

}  // namespace graspd::service
