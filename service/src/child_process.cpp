#include "graspd/service/child_process.hpp"

#include <csignal>
#include <cstring>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace graspd::service {
namespace {
/// Closes every descriptor above stderr in a forked child (async-signal-safe: no allocation).
/// Without it a worker inherits the daemon's DDS sockets and files (fork/exec keeps every
/// descriptor that is not close-on-exec, and Cyclone's sockets are not).
void close_inherited_descriptors() {
  if (close_range(3, ~0U, 0) == 0) return;
  // Kernels before 5.9 have no close_range: close one by one up to the descriptor limit.
  rlimit limit{};
  const rlim_t n = getrlimit(RLIMIT_NOFILE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY ? limit.rlim_cur : 65536;
  for (rlim_t fd = 3; fd < n; ++fd) close(static_cast<int>(fd));
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exited with " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "stopped";
}
}  // namespace

ChildProcess::ChildProcess(const std::string& path, const std::vector<std::string>& args,
                           const std::vector<std::string>& environment) {
  std::vector<std::string> all{path};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The child's environment, made before fork (the child may not allocate).
  std::vector<std::string> env = environment;
  for (char** e = environ; *e; ++e) {
    const std::string var(*e);
    const std::string name = var.substr(0, var.find('='));
    bool replaced = false;
    for (const auto& set : environment) replaced = replaced || set.rfind(name + "=", 0) == 0;
    if (!replaced) env.push_back(var);
  }
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid_ == 0) {
    // Child: only async-signal-safe calls until exec.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
    setpgid(0, 0);  // own process group: Ctrl-C in a terminal reaches only the daemon, which stops us
    close_inherited_descriptors();
    execve(path.c_str(), argv.data(), envp.data());
    _exit(127);
  }
}

ChildProcess::~ChildProcess() {
  if (!reaped_) stop(std::chrono::milliseconds(2000));
}

std::optional<std::string> ChildProcess::poll() {
  if (reaped_) return exit_;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    reaped_ = true;
    exit_ = describe(status);
    return exit_;
  }
  return std::nullopt;
}

void ChildProcess::signal(int sig) const {
  if (!reaped_) kill(pid_, sig);
}

std::string ChildProcess::stop(std::chrono::milliseconds grace) {
  if (reaped_) return exit_;
  kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (std::chrono::steady_clock::now() < deadline) {
    if (poll()) return exit_;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  reaped_ = true;
  exit_ = describe(status) + " (after SIGKILL)";
  return exit_;
}

}  // namespace graspd::service
