#pragma once
/// @file
/// Every request the daemon has forwarded and not yet answered, and which worker holds it. It is
/// how graspd keeps its promise: each request gets exactly one result.

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "graspd/common/stages.hpp"

namespace graspd::service {

/// The workers in pipeline order; a request moves forward through them.
enum class Stage { Daemon = 0, Perception = 1, Inference = 2, Planner = 3 };

/// The stage a worker stands for.
Stage stage_of(Worker worker);
/// The stage a worker name stands for (Daemon for an unknown name).
Stage stage_of(const std::string& worker);

class RequestTracker {
 public:
  using Clock = std::chrono::steady_clock;

  struct Request {
    uint64_t id = 0;
    Clock::time_point received;
    Clock::time_point deadline;
    Stage stage = Stage::Daemon;
    int32_t stamp_sec = 0;
    uint32_t stamp_nanosec = 0;
    uint64_t inference = 0;  ///< the inference worker it was assigned to (its instance; 0: none)
  };

  /// Starts tracking; false when the id is already in flight.
  bool add(uint64_t id, Clock::time_point now, std::chrono::duration<double> timeout, int32_t stamp_sec = 0,
           uint32_t stamp_nanosec = 0);
  /// The same with the deadline given (a request that waited in the daemon keeps its own).
  bool add(uint64_t id, Clock::time_point received, Clock::time_point deadline, int32_t stamp_sec = 0,
           uint32_t stamp_nanosec = 0);
  /// Records the inference worker the request was assigned to.
  void assign(uint64_t id, uint64_t inference);
  /// Requests assigned to an inference worker and not yet answered.
  size_t assigned_to(uint64_t inference) const;
  /// A worker reported that it took the request (stages only move forward).
  void advance(uint64_t id, Stage stage);
  /// Stops tracking and returns the request, or nothing if it was not in flight (a late or
  /// duplicate answer, which the daemon then drops).
  std::optional<Request> complete(uint64_t id);
  /// Stops tracking every request at or before `stage`: when that worker dies they are lost.
  std::vector<Request> fail_up_to(Stage stage);
  /// Stops tracking the requests assigned to an inference worker that have not passed it: when it
  /// dies they are lost (the pool's other workers lose nothing).
  std::vector<Request> fail_assigned(uint64_t inference);
  /// Stops tracking every request past its deadline.
  std::vector<Request> expire(Clock::time_point now);
  /// Stops tracking everything (shutdown).
  std::vector<Request> drain();

  size_t in_flight() const { return requests_.size(); }
  bool contains(uint64_t id) const { return requests_.count(id) != 0; }

 private:
  std::map<uint64_t, Request> requests_;
};

}  // namespace graspd::service
