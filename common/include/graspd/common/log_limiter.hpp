#pragma once
/// @file
/// Rate-limited logging of one kind of message: at most one per period gets through, and the
/// next one that does says how many were held back meanwhile.

#include <chrono>
#include <cstdint>

namespace graspd {

class LogLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  /// True when a message may be logged at `now` (the first always may); `held_back` is then the
  /// number of messages refused since the last one let through. False counts one more refused.
  bool allow(Clock::time_point now, std::chrono::duration<double> period, uint64_t& held_back) {
    if (last_ != Clock::time_point{} && now - last_ < period) {
      ++held_back_;
      return false;
    }
    last_ = now;
    held_back = held_back_;
    held_back_ = 0;
    return true;
  }

 private:
  Clock::time_point last_{};
  uint64_t held_back_ = 0;
};

}  // namespace graspd
