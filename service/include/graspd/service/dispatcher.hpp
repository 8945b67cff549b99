#pragma once
/// @file
/// The daemon's dispatcher: the admission of a new request, the line of those waiting for room in
/// the pipeline (a newer frame of a stream replaces the one waiting), which inference worker serves
/// each, the timeouts, and exactly one answer for every request. It knows no DDS: the daemon hands it
/// each request's frame, tells it when a result came back, and gives it two functions, one to hand a
/// frame to perception, one to answer a request with an error, and one that names a request for a
/// person.

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "graspd/service/config.hpp"
#include "graspd/service/frame_queue.hpp"
#include "graspd/service/request_tracker.hpp"
#include "graspd/service/supervisor.hpp"

namespace graspd::service {

/// Why a request was answered without a result.
enum class Refusal { Unavailable, InvalidFrame, Skipped, Timeout, WorkerFailed };

/// An answer without a result: to request `id`, with the frame's stamp.
struct ErrorAnswer {
  uint64_t id = 0;
  int32_t stamp_sec = 0;
  uint32_t stamp_nanosec = 0;
  Refusal code = Refusal::Unavailable;
  std::string message;
  /// When the request arrived, for the service's latency; none for a request refused at once.
  std::optional<std::chrono::steady_clock::time_point> received;
};

/// `Frame` is what a request carries (the daemon's HeldFrame): `stamp_sec()` and `stamp_nanosec()`.
template <class Frame>
class Dispatcher {
 public:
  using Clock = std::chrono::steady_clock;
  using Answer = std::function<void(const ErrorAnswer&)>;
  /// Hands a frame to perception for the inference worker `inference`; "" when it went, else why not.
  using Hand = std::function<std::string(uint64_t id, const Frame& frame, uint64_t inference)>;
  /// How the log and the answers call request `id` ("request 7", "ROS 2 image #3").
  using Name = std::function<std::string(uint64_t id)>;

  Dispatcher(const ServiceConfig& config, Answer answer, Hand hand, Name name)
      : config_(config), answer_(std::move(answer)), hand_(std::move(hand)), name_(std::move(name)) {}

  /// A request joins the line (docs/service.md "Overload"): refused when `not_ready` says why
  /// graspd cannot serve, when its id is in flight, or when graspd holds service.max_in_flight
  /// requests; a newer frame of a stream with one waiting replaces that one, which is answered
  /// "skipped" (never refused: it holds nothing more). `make_frame()` makes the frame the line
  /// holds, only once the request is admitted: a refused request's frame is never copied.
  template <class MakeFrame>
  void admit(uint64_t id, const std::string& stream, int32_t stamp_sec, uint32_t stamp_nanosec,
             MakeFrame&& make_frame, const std::string& not_ready, Clock::time_point now) {
    const auto refuse = [&](Refusal code, std::string message) {
      answer_({id, stamp_sec, stamp_nanosec, code, std::move(message), std::nullopt});
    };
    if (!not_ready.empty()) return refuse(Refusal::Unavailable, "graspd is not ready: " + not_ready);
    if (tracker_.contains(id) || waiting_.contains(id)) {
      return refuse(Refusal::InvalidFrame, "request id " + std::to_string(id) + " is already in flight");
    }
    if (!waiting_.waiting(stream) && held() >= static_cast<size_t>(config_.max_in_flight)) {
      return refuse(Refusal::Unavailable,
                    fmt::format("graspd is overloaded: it holds {} requests (service.max_in_flight), {} of them "
                                "waiting for the pipeline; send fewer frames or give them a stream_id (a newer frame "
                                "of a stream replaces the one waiting)",
                                held(), waiting_.size()));
    }
    auto replaced = waiting_.push({id, stream, now, now + timeout(), make_frame()});
    if (replaced) {
      ++skipped_;
      answer(*replaced, Refusal::Skipped,
             fmt::format("skipped: replaced by {}, a newer frame of stream '{}', before graspd could serve it",
                         name_(id), stream));
    }
  }

  /// Hands waiting requests to perception while graspd is ready and the pipeline has room
  /// (service.pipeline_depth per inference worker that serves), oldest turn first, each to the
  /// least-loaded inference worker of `workers`.
  void dispatch(Supervisor& workers, const std::function<bool()>& ready, Clock::time_point now) {
    while (!waiting_.empty() && ready() &&
           tracker_.in_flight() < static_cast<size_t>(config_.pipeline_depth) * workers.inference_serving()) {
      const WorkerSlot* inference =
          workers.assign_inference([&](uint64_t instance) { return tracker_.assigned_to(instance); }, now);
      if (!inference) return;
      auto e = waiting_.pop();
      tracker_.add(e->id, e->received, e->deadline, e->frame.stamp_sec(), e->frame.stamp_nanosec());
      tracker_.assign(e->id, inference->instance);
      const std::string why = hand_(e->id, e->frame, inference->instance);
      if (!why.empty()) {
        if (auto req = tracker_.complete(e->id)) {
          answer(*req, Refusal::Unavailable, "could not hand the frame to perception: " + why);
        }
      }
    }
  }

  /// A worker took the request (stages only move forward).
  void advance(uint64_t id, Stage stage) { tracker_.advance(id, stage); }
  /// A worker's result: the request, or none when it was answered already (a late answer).
  std::optional<RequestTracker::Request> complete(uint64_t id) { return tracker_.complete(id); }

  /// A worker that died or was lost takes with it the requests at its stage or before (they would
  /// reach it next); of a pool's inference worker, only those assigned to it.
  void worker_failed(const WorkerSlot& w, const std::string& how) {
    std::vector<RequestTracker::Request> lost;
    if (w.stage != Stage::Inference) {
      lost = tracker_.fail_up_to(w.stage);
    } else if (w.instance != 0) {  // never heard from: nothing was assigned to it
      lost = tracker_.fail_assigned(w.instance);
    }
    for (const auto& req : lost) {
      answer(req, Refusal::WorkerFailed, "worker " + w.name + " " + how + " while the request was in flight");
    }
  }

  /// Answers every request past its deadline, in the pipeline or still waiting.
  void expire(Clock::time_point now) {
    for (const auto& req : tracker_.expire(now)) {
      answer(req, Refusal::Timeout,
             fmt::format("no result within {} s (service.request_timeout_s)", config_.request_timeout_s));
    }
    for (const auto& e : waiting_.expire(now)) {
      answer(e, Refusal::Timeout,
             fmt::format("no result within {} s (service.request_timeout_s): it waited for the pipeline all that "
                         "time",
                         config_.request_timeout_s));
    }
  }

  /// Answers everything held (shutdown).
  void drain(const std::string& why) {
    for (const auto& req : tracker_.drain()) answer(req, Refusal::Unavailable, why);
    for (const auto& e : waiting_.drain()) answer(e, Refusal::Unavailable, why);
  }

  /// Requests graspd holds: handed to the workers or waiting for room (service.max_in_flight).
  size_t held() const { return tracker_.in_flight() + waiting_.size(); }
  size_t in_flight() const { return tracker_.in_flight(); }
  size_t waiting() const { return waiting_.size(); }
  /// Requests assigned to an inference worker and not yet answered.
  size_t assigned_to(uint64_t inference) const { return tracker_.assigned_to(inference); }
  /// Frames replaced by a newer one of their stream.
  uint64_t skipped() const { return skipped_; }

 private:
  Clock::duration timeout() const {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.request_timeout_s));
  }
  void answer(const RequestTracker::Request& req, Refusal code, std::string message) {
    answer_({req.id, req.stamp_sec, req.stamp_nanosec, code, std::move(message), req.received});
  }
  void answer(const typename FrameQueue<Frame>::Entry& e, Refusal code, std::string message) {
    answer_({e.id, e.frame.stamp_sec(), e.frame.stamp_nanosec(), code, std::move(message), std::nullopt});
  }

  const ServiceConfig& config_;
  Answer answer_;
  Hand hand_;
  Name name_;
  RequestTracker tracker_;
  FrameQueue<Frame> waiting_;
  uint64_t skipped_ = 0;
};

}  // namespace graspd::service
