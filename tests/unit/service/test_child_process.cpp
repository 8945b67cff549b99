// The RAII child process the daemon runs its workers in (service/child_process.hpp): exit status
// reporting, stopping, and no process left behind.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include "graspd/common/paths.hpp"
#include "graspd/service/child_process.hpp"

namespace graspd::service {
namespace {

using std::chrono::milliseconds;
using SteadyClock = std::chrono::steady_clock;

/// Polls until the child reports its end or `timeout` passes.
std::optional<std::string> wait_for_exit(ChildProcess& child, milliseconds timeout = milliseconds(5000)) {
  const auto deadline = SteadyClock::now() + timeout;
  while (SteadyClock::now() < deadline) {
    if (auto status = child.poll()) return status;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return std::nullopt;
}

bool process_exists(pid_t pid) { return kill(pid, 0) == 0 || errno != ESRCH; }

// A child sees the parent's environment with the variables it was given set or replaced (the
// daemon gives each worker its DDS Security identity this way).
TEST(ChildProcess, GetsTheParentsEnvironmentWithTheGivenVariablesSet) {
  ::setenv("GRASPD_TEST_KEPT", "kept", 1);
  ::setenv("GRASPD_TEST_REPLACED", "parent", 1);
  ChildProcess child("/bin/sh",
                     {"-c", "test \"$GRASPD_TEST_KEPT\" = kept && test \"$GRASPD_TEST_REPLACED\" = child && "
                            "test \"$GRASPD_TEST_NEW\" = new"},
                     {"GRASPD_TEST_REPLACED=child", "GRASPD_TEST_NEW=new"});
  EXPECT_EQ(wait_for_exit(child).value_or("still running"), "exited with 0");
}

// The exit code comes back as "exited with N", and stays available after reaping.
TEST(ChildProcess, ReportsExitCode) {
  ChildProcess child("/bin/sh", {"-c", "exit 3"});
  EXPECT_GT(child.pid(), 0);
  const auto status = wait_for_exit(child);
  ASSERT_TRUE(status.has_value()) << "child did not exit";
  EXPECT_EQ(*status, "exited with 3");
  EXPECT_EQ(child.poll(), std::optional<std::string>("exited with 3"));
  EXPECT_EQ(child.stop(milliseconds(100)), "exited with 3");  // already reaped: no-op
}

// A running child is not reported as ended.
TEST(ChildProcess, RunningChildPollsEmpty) {
  ChildProcess child("/bin/sleep", {"30"});
  std::this_thread::sleep_for(milliseconds(50));
  EXPECT_FALSE(child.poll().has_value());
  EXPECT_TRUE(process_exists(child.pid()));
}

// stop() sends SIGTERM, which ends sleep at once: well within a second, and reaped.
TEST(ChildProcess, StopTerminatesQuickly) {
  ChildProcess child("/bin/sleep", {"30"});
  const pid_t pid = child.pid();
  const auto start = SteadyClock::now();
  const std::string status = child.stop(milliseconds(2000));
  const auto took = SteadyClock::now() - start;
  EXPECT_EQ(status, "killed by signal " + std::to_string(SIGTERM));
  EXPECT_LT(took, std::chrono::seconds(1));
  EXPECT_FALSE(process_exists(pid));
}

// A child that ignores SIGTERM is killed once the grace period is over.
TEST(ChildProcess, StopEscalatesToSigkill) {
  ChildProcess child("/bin/sh", {"-c", "trap '' TERM; exec /bin/sleep 30"});
  std::this_thread::sleep_for(milliseconds(100));  // let the trap be installed before exec
  const pid_t pid = child.pid();
  const auto start = SteadyClock::now();
  const std::string status = child.stop(milliseconds(200));
  const auto took = SteadyClock::now() - start;
  EXPECT_EQ(status, "killed by signal " + std::to_string(SIGKILL) + " (after SIGKILL)");
  EXPECT_GE(took, milliseconds(200));
  EXPECT_LT(took, std::chrono::seconds(2));
  EXPECT_FALSE(process_exists(pid));
}

TEST(ChildProcess, SignalIsDelivered) {
  ChildProcess child("/bin/sleep", {"30"});
  child.signal(SIGKILL);
  const auto status = wait_for_exit(child);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(*status, "killed by signal " + std::to_string(SIGKILL));
}

// Destroying a ChildProcess whose child still runs stops and reaps it: no process, no zombie.
TEST(ChildProcess, DestructorLeavesNoProcess) {
  pid_t pid = -1;
  {
    auto child = std::make_unique<ChildProcess>("/bin/sleep", std::vector<std::string>{"30"});
    pid = child->pid();
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(milliseconds(20));
    ASSERT_TRUE(process_exists(pid));
  }
  errno = 0;
  EXPECT_EQ(kill(pid, 0), -1);
  EXPECT_EQ(errno, ESRCH);
}

/// What each descriptor above stderr of a process refers to ("socket:[123]", a path), from /proc/PID/fd.
std::vector<std::string> descriptor_targets(pid_t pid) {
  std::vector<std::string> targets;
  const std::string dir_path = "/proc/" + std::to_string(pid) + "/fd";
  DIR* dir = opendir(dir_path.c_str());
  if (!dir) return targets;
  while (const dirent* e = readdir(dir)) {
    if (e->d_name[0] == '.' || std::stoi(e->d_name) <= 2) continue;
    char target[512] = {};
    const ssize_t n = readlink((dir_path + "/" + e->d_name).c_str(), target, sizeof target - 1);
    if (n > 0) targets.emplace_back(target, static_cast<size_t>(n));
  }
  closedir(dir);
  return targets;
}

// Sockets and files the parent holds without close-on-exec (as Cyclone's are) do not reach the
// child. (The child may open files of its own, as sleep's locale set-up does for a moment: what
// must not be there is anything of the parent's.)
TEST(ChildProcess, InheritsNoDescriptorOfItsParent) {
  const int sock = socket(AF_INET, SOCK_DGRAM, 0);  // no SOCK_CLOEXEC, like a DDS socket
  ASSERT_GE(sock, 3);
  std::vector<std::string> parents = descriptor_targets(getpid());
  ASSERT_FALSE(parents.empty());
  ChildProcess child("/bin/sleep", {"30"});
  // /proc/PID/fd shows the parent's table until exec has run: read the child's descriptors only
  // once its executable is sleep (exec never goes back).
  bool exec_done = false;
  for (int i = 0; i < 500 && !exec_done; ++i) {
    char exe[256] = {};
    const ssize_t n = readlink(("/proc/" + std::to_string(child.pid()) + "/exe").c_str(), exe, sizeof exe - 1);
    exec_done = n > 0 && std::string(exe, static_cast<size_t>(n)).find("sleep") != std::string::npos;
    if (!exec_done) std::this_thread::sleep_for(milliseconds(10));
  }
  ASSERT_TRUE(exec_done) << "the child never ran /bin/sleep";
  const std::vector<std::string> childs = descriptor_targets(child.pid());
  close(sock);
  for (const auto& target : childs) {
    EXPECT_EQ(std::count(parents.begin(), parents.end(), target), 0) << "the child holds the parent's " << target;
  }
}

// A path that cannot be executed must not look like a running worker.
TEST(ChildProcess, MissingExecutableFails) {
  try {
    ChildProcess child("/nonexistent/graspd-worker", {});
    const auto status = wait_for_exit(child);
    ASSERT_TRUE(status.has_value()) << "a child that could not exec kept running";
    EXPECT_NE(*status, "exited with 0");
  } catch (const std::runtime_error&) {
    SUCCEED();  // reporting the failure at construction is fine too
  }
}

// Workers are found beside the running binary: an existing, absolute directory.
TEST(ExecutableDir, IsAnExistingAbsoluteDirectory) {
  const std::string dir = executable_dir();
  ASSERT_FALSE(dir.empty());
  EXPECT_EQ(dir.front(), '/');
  EXPECT_NE(dir.back(), '/');
  struct stat st {};
  ASSERT_EQ(stat(dir.c_str(), &st), 0) << dir;
  EXPECT_TRUE(S_ISDIR(st.st_mode)) << dir;
}

}  // namespace
}  // namespace graspd::service
