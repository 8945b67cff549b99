#include "graspd/common/worker.hpp"

#include <unistd.h>

#include <random>

#include <spdlog/spdlog.h>

#include "graspd/common/endpoints.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/common/topics.hpp"

namespace graspd {
namespace {

/// A worker process's instance: 64 random bits, never 0 (0 means "none" to the daemon).
uint64_t draw_instance() {
  std::random_device rd;
  uint64_t id = 0;
  while (id == 0) id = (static_cast<uint64_t>(rd()) << 32) | rd();
  return id;
}

}  // namespace

graspd_v1_Time now_stamp() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return {static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000)};
}

WorkerLink::WorkerLink(dds::Participant& participant, Worker worker, double heartbeat_period_s)
    : worker_(worker),
      host_(host_name()),
      instance_(draw_instance()),
      period_(heartbeat_period_s),
      events_(participant, endpoints::stage_event()),
      results_(participant, endpoints::worker_result()),
      heartbeats_(participant, endpoints::heartbeat()) {}

void WorkerLink::accepted(uint64_t request_id) {
  graspd_v1_StageEvent e{request_id, wire::to_wire(worker_)};
  events_.write(e);
}

void WorkerLink::fail(uint64_t request_id, const graspd_v1_FrameHeader& header, graspd_v2_ResultStatus status,
                      const std::string& message) {
  spdlog::warn("request {}: {}", request_id, message);
  graspd_v3_GraspResult r{};
  r.header = header;
  r.request_id = request_id;
  r.status = status;
  r.message = wire::lend(message);
  results_.write(r);
}

void WorkerLink::finish(const graspd_v3_GraspResult& result) { results_.write(result); }

WorkerLink::~WorkerLink() { stop_heartbeats(); }

void WorkerLink::stop_heartbeats() {
  stop_ = true;
  if (heartbeat_thread_.joinable()) heartbeat_thread_.join();
}

void WorkerLink::record(double ms, bool ok) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++served_;
  if (!ok) ++errors_;
  latency_.add(ms);
}

void WorkerLink::start_heartbeats(std::function<bool()> connected, std::string proposer, std::string model) {
  heartbeat_thread_ = std::thread([this, connected = std::move(connected), proposer = std::move(proposer),
                                   model = std::move(model)] {
    const auto tick = std::chrono::milliseconds(10);
    auto next = std::chrono::steady_clock::now();
    while (!stop_) {
      if (std::chrono::steady_clock::now() >= next) {
        try {
          publish_heartbeat(connected(), proposer, model);
        } catch (const std::exception& e) {
          spdlog::warn("heartbeat not sent: {}", e.what());
        }
        next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period_);
      }
      std::this_thread::sleep_for(tick);
    }
  });
}

void WorkerLink::publish_heartbeat(bool connected, const std::string& proposer, const std::string& model) {
  graspd_v1_Heartbeat h{};
  h.worker = const_cast<char*>(name());
  h.instance = instance_;
  h.host = wire::lend(host_);
  h.pid = static_cast<int32_t>(getpid());
  h.connected = connected;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    h.frames_served = served_;
    h.errors = errors_;
    h.latency_p50_ms = latency_.percentile(0.5);
    h.latency_p99_ms = latency_.percentile(0.99);
  }
  h.proposer = wire::lend(proposer);
  h.model = wire::lend(model);
  heartbeats_.write(h);
}

}  // namespace graspd
