#include "graspd/service/request_tracker.hpp"

namespace graspd::service {

Stage stage_of(Worker worker) {
  switch (worker) {
    case Worker::Perception: return Stage::Perception;
    case Worker::Inference: return Stage::Inference;
    case Worker::Planner: return Stage::Planner;
  }
  return Stage::Daemon;
}

Stage stage_of(const std::string& worker) {
  const auto w = parse_worker(worker);
  return w ? stage_of(*w) : Stage::Daemon;
}

bool RequestTracker::add(uint64_t id, Clock::time_point now, std::chrono::duration<double> timeout,
                         int32_t stamp_sec, uint32_t stamp_nanosec) {
  return add(id, now, now + std::chrono::duration_cast<Clock::duration>(timeout), stamp_sec, stamp_nanosec);
}

bool RequestTracker::add(uint64_t id, Clock::time_point received, Clock::time_point deadline, int32_t stamp_sec,
                         uint32_t stamp_nanosec) {
  if (requests_.count(id)) return false;
  Request r;
  r.id = id;
  r.received = received;
  r.deadline = deadline;
  r.stamp_sec = stamp_sec;
  r.stamp_nanosec = stamp_nanosec;
  requests_.emplace(id, r);
  return true;
}

void RequestTracker::assign(uint64_t id, uint64_t inference) {
  auto it = requests_.find(id);
  if (it != requests_.end()) it->second.inference = inference;
}

size_t RequestTracker::assigned_to(uint64_t inference) const {
  size_t n = 0;
  for (const auto& [id, r] : requests_) n += r.inference == inference;
  return n;
}

void RequestTracker::advance(uint64_t id, Stage stage) {
  auto it = requests_.find(id);
  if (it != requests_.end() && stage > it->second.stage) it->second.stage = stage;
}

std::optional<RequestTracker::Request> RequestTracker::complete(uint64_t id) {
  auto it = requests_.find(id);
  if (it == requests_.end()) return std::nullopt;
  Request r = it->second;
  requests_.erase(it);
  return r;
}

template <class Pred>
static std::vector<RequestTracker::Request> take_if(std::map<uint64_t, RequestTracker::Request>& m, Pred pred) {
  std::vector<RequestTracker::Request> out;
  for (auto it = m.begin(); it != m.end();) {
    if (pred(it->second)) {
      out.push_back(it->second);
      it = m.erase(it);
    } else {
      ++it;
    }
  }
  return out;
}

std::vector<RequestTracker::Request> RequestTracker::fail_up_to(Stage stage) {
  return take_if(requests_, [stage](const Request& r) { return r.stage <= stage; });
}

std::vector<RequestTracker::Request> RequestTracker::fail_assigned(uint64_t inference) {
  return take_if(requests_,
                 [inference](const Request& r) { return r.inference == inference && r.stage <= Stage::Inference; });
}

std::vector<RequestTracker::Request> RequestTracker::expire(Clock::time_point now) {
  return take_if(requests_, [now](const Request& r) { return r.deadline <= now; });
}

std::vector<RequestTracker::Request> RequestTracker::drain() {
  return take_if(requests_, [](const Request&) { return true; });
}

}  // namespace graspd::service
