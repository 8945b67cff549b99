#pragma once
/// @file
/// The frames the daemon holds back while its pipeline is full (docs/service.md "Overload"): a
/// line in which each stream keeps at most one frame. A newer frame of a stream takes the place
/// in the line of the one waiting, which is handed back to be answered "skipped" (a robot wants
/// grasps for what its camera sees now, not for what it saw a second ago); frames without a stream
/// id each wait their own turn. The front of the line is the oldest turn, so a fast stream never
/// pushes a slow one back.

#include <chrono>
#include <cstdint>
#include <iterator>
#include <list>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace graspd::service {

template <class Frame>
class FrameQueue {
 public:
  using Clock = std::chrono::steady_clock;

  struct Entry {
    uint64_t id = 0;
    std::string stream;  ///< "" = a frame of no stream: never replaced
    Clock::time_point received, deadline;
    Frame frame;
  };

  /// Joins the line, or takes the place of the waiting frame of the same stream, which it returns.
  std::optional<Entry> push(Entry entry) {
    if (!entry.stream.empty()) {
      auto found = by_stream_.find(entry.stream);
      if (found != by_stream_.end()) {
        std::optional<Entry> replaced(std::move(*found->second));
        *found->second = std::move(entry);
        return replaced;
      }
    }
    line_.push_back(std::move(entry));
    if (!line_.back().stream.empty()) by_stream_[line_.back().stream] = std::prev(line_.end());
    return std::nullopt;
  }

  /// The front of the line, which leaves it.
  std::optional<Entry> pop() {
    if (line_.empty()) return std::nullopt;
    return take(line_.begin());
  }

  /// Every frame past its deadline, which leaves the line.
  std::vector<Entry> expire(Clock::time_point now) {
    std::vector<Entry> out;
    for (auto it = line_.begin(); it != line_.end();) {
      auto next = std::next(it);
      if (it->deadline <= now) out.push_back(take(it));
      it = next;
    }
    return out;
  }

  /// Everything (shutdown).
  std::vector<Entry> drain() {
    std::vector<Entry> out;
    while (!line_.empty()) out.push_back(take(line_.begin()));
    return out;
  }

  size_t size() const { return line_.size(); }
  bool empty() const { return line_.empty(); }
  bool contains(uint64_t id) const {
    for (const auto& e : line_) {
      if (e.id == id) return true;
    }
    return false;
  }
  /// Whether a frame of this stream waits (a new one would replace it instead of joining).
  bool waiting(const std::string& stream) const { return !stream.empty() && by_stream_.count(stream) != 0; }

 private:
  using Line = std::list<Entry>;

  Entry take(typename Line::iterator it) {
    if (!it->stream.empty()) by_stream_.erase(it->stream);
    Entry e = std::move(*it);
    line_.erase(it);
    return e;
  }

  Line line_;
  std::map<std::string, typename Line::iterator> by_stream_;
};

}  // namespace graspd::service
