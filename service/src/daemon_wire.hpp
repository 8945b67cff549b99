#pragma once
/// @file
/// The daemon's parts without DDS (supervisor, dispatcher) to and from the wire's types.

#include <string>

#include "graspd/common/wire.hpp"
#include "graspd/service/dispatcher.hpp"
#include "graspd/service/supervisor.hpp"

namespace graspd::service {

inline graspd_v1_WorkerState to_wire(WorkerState s) {
  switch (s) {
    case WorkerState::Stopped: return graspd_v1_WORKER_STOPPED;
    case WorkerState::Starting: return graspd_v1_WORKER_STARTING;
    case WorkerState::Running: return graspd_v1_WORKER_RUNNING;
    case WorkerState::Restarting: return graspd_v1_WORKER_RESTARTING;
  }
  return graspd_v1_WORKER_STOPPED;
}

/// The wire's heartbeat.
inline WorkerHeartbeat from_wire(const graspd_v1_Heartbeat& h) {
  WorkerHeartbeat out;
  out.worker = wire::to_string(h.worker);
  out.host = wire::to_string(h.host);
  out.pid = h.pid;
  out.instance = h.instance;
  out.connected = h.connected;
  out.frames_served = h.frames_served;
  out.errors = h.errors;
  out.latency_p50_ms = h.latency_p50_ms;
  out.latency_p99_ms = h.latency_p99_ms;
  out.proposer = wire::to_string(h.proposer);
  out.model = wire::to_string(h.model);
  return out;
}

inline graspd_v2_ResultStatus to_wire(Refusal code) {
  switch (code) {
    case Refusal::Unavailable: return graspd_v2_STATUS_UNAVAILABLE;
    case Refusal::InvalidFrame: return graspd_v2_STATUS_INVALID_FRAME;
    case Refusal::Skipped: return graspd_v2_STATUS_SKIPPED;
    case Refusal::Timeout: return graspd_v2_STATUS_TIMEOUT;
    case Refusal::WorkerFailed: return graspd_v2_STATUS_WORKER_FAILED;
  }
  return graspd_v2_STATUS_INTERNAL_ERROR;
}

}  // namespace graspd::service
