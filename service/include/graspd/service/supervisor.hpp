#pragma once
/// @file
/// The daemon's supervisor: the pipeline's workers, each started here as a child process or joined
/// from another host by its heartbeats; their heartbeat deadlines, restarts with back-off, and which
/// of them serve. It knows no DDS: the daemon hands it every heartbeat and calls supervise() on each
/// pass of its loop, and the supervisor tells the daemon of a worker that died or was lost, so that
/// the requests that worker held are answered.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "graspd/common/log_limiter.hpp"
#include "graspd/service/child_process.hpp"
#include "graspd/service/config.hpp"
#include "graspd/service/request_tracker.hpp"

namespace graspd::service {

/// How the daemon starts its workers.
struct WorkerLaunch {
  std::string directory;    ///< where graspd-perception, -inference, -planner are
  std::string config_file;  ///< passed on as --config (empty = none)
  uint32_t domain_id = 0;
  std::string service;      ///< passed on as --service (empty = the unnamed service)
  std::string log_level = "info";

  /// "domain 7" or "domain 7, service robot-a", for messages.
  std::string where() const;
  /// The options that put a worker where the daemon is: --domain, and --service when it has one.
  std::vector<std::string> place_args() const;
};

/// A worker's state as the service status reports it.
enum class WorkerState { Stopped, Starting, Running, Restarting };
const char* to_string(WorkerState state);

/// A worker's heartbeat as the supervisor reads it.
struct WorkerHeartbeat {
  std::string worker;  ///< "perception", "inference" or "planner"
  std::string host;
  int32_t pid = 0;
  uint64_t instance = 0;   ///< the process's own random id (an inference worker's frame topic)
  bool connected = false;  ///< its readers and writers have matched the daemon's
  uint64_t frames_served = 0, errors = 0;
  double latency_p50_ms = 0, latency_p99_ms = 0;
  std::string proposer, model;  ///< inference: what it runs
};

/// One worker of the pipeline. A local one is a child process the supervisor starts and restarts;
/// a remote one (of a stage left out of service.workers) is a process that joined by its
/// heartbeats, from any host of the domain: it is watched by its heartbeats only and never
/// restarted from here. Inference may have several (a pool), the other stages one each.
struct WorkerSlot {
  using Clock = std::chrono::steady_clock;

  std::string name;
  Stage stage = Stage::Daemon;
  bool local = true;
  std::unique_ptr<ChildProcess> process;  ///< local
  std::string host;                       ///< remote: of the process that joined (kept once it is lost)
  int32_t pid = 0;                        ///< remote: that process's pid, 0 while none has joined
  uint64_t instance = 0;                  ///< of the current process, 0 before it is heard
  bool lost = false;                      ///< remote: its heartbeats stopped
  bool heard = false;                     ///< a heartbeat came from the current process
  Clock::time_point last_assigned{};      ///< inference: when it was last given a request
  WorkerState state = WorkerState::Stopped;
  uint32_t restarts = 0;
  double backoff_s = 0;
  Clock::time_point started{}, last_heartbeat{}, restart_at{};
  bool connected = false;
  uint64_t served = 0, errors = 0;
  double p50 = 0, p99 = 0;

  int32_t current_pid() const { return local ? (process ? process->pid() : 0) : pid; }
  /// Running, and its endpoints matched the daemon's.
  bool serving() const { return state == WorkerState::Running && connected; }
  /// An inference worker a request may be given: it serves, and its instance is known.
  bool assignable() const { return stage == Stage::Inference && serving() && instance != 0; }
};

class Supervisor {
 public:
  using Clock = std::chrono::steady_clock;
  /// How long a local worker has to end after SIGTERM when the daemon stops, before SIGKILL.
  static constexpr std::chrono::milliseconds kStopGrace{3000};

  /// Told of a worker that died or was lost, with how ("exited with 1", "on host-b (pid 7) sent no
  /// heartbeat for 3.0 s"), before the slot forgets the process: the requests it held are lost.
  using WorkerFailed = std::function<void(const WorkerSlot& worker, const std::string& how)>;

  /// One slot per stage (inference: service.inference_workers when started here), local for the
  /// stages in service.workers.
  Supervisor(const ServiceConfig& config, WorkerLaunch launch, std::string this_host, WorkerFailed failed);

  /// Starts every local worker; logs the stages that wait for a worker to join.
  void start(Clock::time_point now);
  /// A heartbeat: the slot it belongs to takes it (a process joins a stage left out here).
  void on_heartbeat(const WorkerHeartbeat& heartbeat, Clock::time_point now);
  /// Reaps dead children and restarts them after their back-off, kills a child whose heartbeats
  /// stopped, and declares a remote worker lost when its heartbeats stopped.
  void supervise(Clock::time_point now);
  /// Stops the local workers (SIGTERM, then SIGKILL after kStopGrace); remote ones keep running.
  void stop();

  /// "" when every stage has a worker that serves (inference: one of its pool), else why not.
  std::string not_ready_reason() const;
  /// Inference workers a request may be given.
  size_t inference_serving() const;
  /// The inference worker a new request goes to: of those that serve, the one holding the fewest
  /// requests (`load` of its instance), and of those the one given a request longest ago; it is
  /// marked as given one now. Null when none serves.
  WorkerSlot* assign_inference(const std::function<size_t(uint64_t instance)>& load, Clock::time_point now);

  /// Why a worker does not serve ("" when it does), for a person.
  std::string why_not_serving(const WorkerSlot& w) const;

  const std::vector<WorkerSlot>& workers() const { return workers_; }
  const std::string& this_host() const { return this_host_; }
  const WorkerLaunch& launch() const { return launch_; }
  /// What the inference workers run, as their heartbeats say.
  const std::string& proposer() const { return proposer_; }
  const std::string& model() const { return model_; }

 private:
  WorkerSlot make_slot(const std::string& name, bool local) const;
  void spawn(WorkerSlot& w, Clock::time_point now);
  void on_death(WorkerSlot& w, const std::string& how, Clock::time_point now);
  void on_lost(WorkerSlot& w);
  WorkerSlot* slot_of(const WorkerHeartbeat& h, Clock::time_point now);

  const ServiceConfig& config_;
  WorkerLaunch launch_;
  std::string this_host_;
  WorkerFailed failed_;
  std::vector<WorkerSlot> workers_;  ///< perception, inference (one or a pool), planner
  std::string proposer_, model_;
  LogLimiter extra_worker_log_;  ///< heartbeats of a second remote worker of a stage
};

}  // namespace graspd::service
