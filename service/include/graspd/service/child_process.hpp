#pragma once
/// @file
/// A child process owned by RAII: started with fork/exec holding only stdin, stdout and stderr of
/// its parent's descriptors, told to die with its parent
/// (PR_SET_PDEATHSIG), reaped without blocking, and stopped (SIGTERM, then SIGKILL) on destruction.

#include <chrono>
#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>

namespace graspd::service {

class ChildProcess {
 public:
  /// Starts `path` with `args` (argv[0] is set to path) and the parent's environment, in which
  /// `environment` ("NAME=value" each) sets or replaces variables. A path that cannot be executed
  /// shows as a child that "exited with 127" (like a shell).
  /// @throws std::runtime_error when fork fails
  ChildProcess(const std::string& path, const std::vector<std::string>& args,
               const std::vector<std::string>& environment = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// Non-blocking: the exit description ("exited with 1", "killed by signal 9") once it ended.
  std::optional<std::string> poll();
  /// Sends a signal (no-op once reaped).
  void signal(int sig) const;
  /// SIGTERM, waits up to `grace`, then SIGKILL; always reaps. Returns the exit description.
  std::string stop(std::chrono::milliseconds grace);

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  std::string exit_;
};

}  // namespace graspd::service
