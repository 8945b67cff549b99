#pragma once
/// @file
/// Waiting in tests for what arrives over DDS or from another process.

#include <chrono>
#include <functional>
#include <thread>

namespace graspd::testing {

/// Polls `done` every `poll` until it is true or `timeout` passes; returns its last answer.
inline bool eventually(const std::function<bool()>& done, std::chrono::milliseconds timeout = std::chrono::seconds(30),
                       std::chrono::milliseconds poll = std::chrono::milliseconds(20)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(poll);
  }
  return true;
}

}  // namespace graspd::testing
