#pragma once
/// @file
/// SIGINT/SIGTERM as a flag that the waiting loops poll, so that every DDS entity is deleted on
/// the way out.

#include <chrono>
#include <functional>

namespace graspd::fastdds {

/// Installs the SIGINT and SIGTERM handlers (and ignores SIGPIPE).
void install_shutdown_handlers();
/// True once SIGINT or SIGTERM arrived.
bool shutdown_requested();
/// The signal that arrived, 0 when none.
int shutdown_signal();

/// The time point `seconds` from now (a subcommand's --timeout).
std::chrono::steady_clock::time_point deadline_after(double seconds);
/// Logs that a signal ended the wait and returns the exit status for it (128 + the signal).
int report_interrupted();

enum class WaitOutcome { kDone, kTimedOut, kInterrupted };

/// Calls `done` every `poll` until it returns true, the deadline passes or a signal arrives.
WaitOutcome wait_until(std::chrono::steady_clock::time_point deadline, const std::function<bool()>& done,
                       std::chrono::milliseconds poll = std::chrono::milliseconds(10));

}  // namespace graspd::fastdds
