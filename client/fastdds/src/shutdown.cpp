#include "shutdown.hpp"

#include <atomic>
#include <csignal>
#include <thread>

#include <spdlog/spdlog.h>

#include "exit_codes.hpp"

namespace graspd::fastdds {
namespace {

std::atomic<int> g_signal{0};

void on_signal(int signo) { g_signal.store(signo); }

}  // namespace

void install_shutdown_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

bool shutdown_requested() { return g_signal.load() != 0; }
int shutdown_signal() { return g_signal.load(); }

std::chrono::steady_clock::time_point deadline_after(double seconds) {
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
}

int report_interrupted() {
  spdlog::warn("interrupted");
  return interrupted_exit_code(shutdown_signal());
}

WaitOutcome wait_until(std::chrono::steady_clock::time_point deadline, const std::function<bool()>& done,
                       std::chrono::milliseconds poll) {
  while (true) {
    if (done()) return WaitOutcome::kDone;
    if (shutdown_requested()) return WaitOutcome::kInterrupted;
    if (std::chrono::steady_clock::now() >= deadline) return WaitOutcome::kTimedOut;
    std::this_thread::sleep_for(poll);
  }
}

}  // namespace graspd::fastdds
