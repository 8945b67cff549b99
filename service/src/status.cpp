#include "graspd/service/status.hpp"

namespace graspd::service {

std::vector<WorkerReport> report_workers(const Supervisor& supervisor,
                                         const std::function<size_t(uint64_t instance)>& assigned_to,
                                         std::chrono::steady_clock::time_point now) {
  std::vector<WorkerReport> out;
  for (const WorkerSlot& w : supervisor.workers()) {
    WorkerReport r;
    r.name = w.name;
    r.state = w.state;
    r.pid = w.current_pid();
    r.restarts = w.restarts;
    r.frames_served = w.served;
    r.errors = w.errors;
    r.latency_p50_ms = w.p50;
    r.latency_p99_ms = w.p99;
    r.local = w.local;
    r.host = w.local ? supervisor.this_host() : w.host;
    r.in_flight = w.stage == Stage::Inference && w.instance != 0 ? static_cast<uint32_t>(assigned_to(w.instance)) : 0;
    r.lost = w.lost;
    r.heartbeat_age_s = w.heard ? std::chrono::duration<double>(now - w.last_heartbeat).count() : -1.0;
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace graspd::service
