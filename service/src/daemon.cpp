#include "graspd/service/daemon.hpp"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "graspd/common/latency.hpp"
#include "graspd/common/log_limiter.hpp"
#include "graspd/common/peer_mismatch.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/common/topics.hpp"
#include "graspd/common/worker.hpp"
#include "graspd/service/child_process.hpp"
#include "graspd/service/frame_queue.hpp"
#include "graspd/service/request_tracker.hpp"
#include "graspd/ros2/names.hpp"
#include "held_frame.hpp"
#include "ros2_front_end.hpp"

namespace graspd::service {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

/// One worker of the pipeline. A local one is a child process the daemon starts and restarts; a
/// remote one (of a stage left out of service.workers) is a process that joined by its
/// heartbeats, from any host of the domain: it is watched by its heartbeats only and never
/// restarted from here. Inference may have several (a pool), the other stages one each.
struct WorkerSlot {
  std::string name;
  Stage stage;
  bool local = true;
  std::unique_ptr<ChildProcess> process;  // local
  std::string host;                       // remote: of the process that joined (kept once it is lost)
  int32_t pid = 0;                        // remote: that process's pid, 0 while none has joined
  uint64_t instance = 0;                  // Heartbeat.instance of the current process, 0 before it is heard
  bool lost = false;                      // remote: its heartbeats stopped
  bool heard = false;                     // a heartbeat came from the current process
  Clock::time_point last_assigned{};      // inference: when it was last given a request
  graspd_v1_WorkerState state = graspd_v1_WORKER_STOPPED;
  uint32_t restarts = 0;
  double backoff_s = 0;
  Clock::time_point started{}, last_heartbeat{}, restart_at{};
  bool connected = false;
  uint64_t served = 0, errors = 0;
  double p50 = 0, p99 = 0;

  int32_t current_pid() const { return local ? (process ? process->pid() : 0) : pid; }
};

}  // namespace

struct Daemon::Impl {
  const Config& config;
  WorkerLaunch launch;
  const Clock::time_point start_time = Clock::now();
  const std::string this_host = host_name();

  dds::Topic<graspd_v1_DepthFrame> public_frame_topic;
  dds::Topic<graspd_v1_GraspResult> public_result_topic;
  dds::Topic<graspd_v2_GraspResult> public_result_v2_topic;
  dds::Topic<graspd_v3_GraspResult> public_result_v3_topic;
  dds::Topic<graspd_v1_ServiceStatus> status_topic;
  dds::Topic<graspd_v1_DeliveryStatus> delivery_topic;
  dds::Topic<graspd_v1_WorkerPlaces> places_topic;
  dds::Topic<graspd_v1_WorkerFrame> worker_frame_topic;
  dds::Topic<graspd_v3_GraspResult> worker_result_topic;
  dds::Topic<graspd_v1_StageEvent> event_topic;
  dds::Topic<graspd_v1_Heartbeat> heartbeat_topic;
  dds::Topic<graspd_v1_ArmPlanResult> public_arm_topic;
  dds::Topic<graspd_v1_JointState> public_joint_topic;
  dds::Topic<graspd_v1_JointState> worker_joint_topic;
  dds::Topic<graspd_v2_MapRequest> public_map_request_topic, worker_map_request_topic;
  dds::Topic<graspd_v2_MapReply> public_map_reply_topic, worker_map_reply_topic;
  dds::Reader<graspd_v1_DepthFrame> requests;
  dds::Writer<graspd_v1_GraspResult> results;     // every answer three times: for v1 readers,
  dds::Writer<graspd_v2_GraspResult> results_v2;  // for v2 readers
  dds::Writer<graspd_v3_GraspResult> results_v3;  // and for v3 readers
  dds::Writer<graspd_v1_ServiceStatus> status;
  dds::Writer<graspd_v1_DeliveryStatus> delivery_status;
  dds::Writer<graspd_v1_WorkerPlaces> places;
  /// The places other daemons of this service publish (not ours: Senders::OthersOnly, so that two
  /// daemons are told apart even where their host names and pids are alike, as in two containers).
  /// One shows only by mistake: both daemons would answer every request.
  dds::Reader<graspd_v1_WorkerPlaces> daemons;
  dds::Writer<graspd_v1_WorkerFrame> to_perception;
  dds::Reader<graspd_v3_GraspResult> worker_results;
  dds::Reader<graspd_v1_StageEvent> events;
  dds::Reader<graspd_v1_Heartbeat> heartbeats;
  dds::Writer<graspd_v1_ArmPlanResult> arm_plans;  // v1 readers' plans, each before its result
  dds::Reader<graspd_v1_JointState> joint_states;
  dds::Writer<graspd_v1_JointState> to_planner_joints;
  // Questions about the kept maps go to the planner, which holds them; their answers come back.
  dds::Reader<graspd_v2_MapRequest> map_requests;
  dds::Writer<graspd_v2_MapRequest> to_planner_map_requests;
  dds::Reader<graspd_v2_MapReply> planner_map_replies;
  dds::Writer<graspd_v2_MapReply> map_replies;
  std::map<uint64_t, Clock::time_point> map_requests_pending;  // forwarded, by deadline
  /// A map request, kept until graspd's map-reply writer reaches the client's reply reader.
  struct HeldMapRequest {
    uint64_t id;
    graspd_v2_MapAction action;
    std::string stream_id;
    std::optional<dds::ParticipantKey> client;  // none: its writer was gone when it was read
    Clock::time_point until;
  };
  std::vector<HeldMapRequest> map_requests_held;
  /// With ros2.enabled: sensor_msgs/JointState on rt/<ros2.joint_states_topic>, as the native ones.
  std::unique_ptr<dds::Topic<sensor_msgs_msg_dds__JointState_>> ros_joint_topic;
  std::unique_ptr<dds::Reader<sensor_msgs_msg_dds__JointState_>> ros_joint_states;
  dds::WaitSet waitset;
  dds::MismatchWatch mismatches;  // peers whose endpoints cannot match ours: logged once each

  std::vector<WorkerSlot> workers;        // perception, inference (one or a pool), planner
  RequestTracker tracker;                 // handed to the workers (service.pipeline_depth per inference worker)
  FrameQueue<HeldFrame> waiting;          // held back until the pipeline has room
  LatencyWindow latency;
  uint64_t received = 0, answered_ok = 0, answered_error = 0, skipped = 0;
  Clock::time_point last_status{};
  uint64_t status_counted = 0;  // received + answered at the last status
  std::string proposer, model;  ///< as the inference worker's heartbeat reports them
  std::unique_ptr<Ros2FrontEnd> ros2;  // ros2.enabled
  // Failed DDS writes (DeliveryStatus): counted, logged at most every service.error_log_period_s.
  uint64_t write_errors = 0, results_undelivered = 0;
  std::string last_write_error;
  LogLimiter error_log;
  LogLimiter joint_log;  // malformed joint states
  LogLimiter extra_worker_log;  // heartbeats of a second remote worker of a stage
  LogLimiter other_daemon_log;  // another daemon of the same service

  Impl(dds::Participant& p, const Config& c, WorkerLaunch l)
      : config(c),
        launch(std::move(l)),
        public_frame_topic(p, topics::kDepthFrame),
        public_result_topic(p, topics::kGraspResult),
        public_result_v2_topic(p, topics::kGraspResultV2),
        public_result_v3_topic(p, topics::kGraspResultV3),
        status_topic(p, topics::kServiceStatus),
        delivery_topic(p, topics::kDeliveryStatus),
        places_topic(p, topics::kWorkerPlaces),
        worker_frame_topic(p, topics::kWorkerFrame),
        worker_result_topic(p, topics::kWorkerResult),
        event_topic(p, topics::kStageEvent),
        heartbeat_topic(p, topics::kHeartbeat),
        public_arm_topic(p, topics::kArmPlans),
        public_joint_topic(p, topics::kJointState),
        worker_joint_topic(p, topics::kWorkerJointState),
        public_map_request_topic(p, topics::kMapRequest),
        worker_map_request_topic(p, topics::kWorkerMapRequest),
        public_map_reply_topic(p, topics::kMapReply),
        worker_map_reply_topic(p, topics::kWorkerMapReply),
        requests(p, public_frame_topic, dds::Qos::Reliable),
        results(p, public_result_topic, dds::Qos::Reliable, c.service.result_history),
        results_v2(p, public_result_v2_topic, dds::Qos::Reliable, c.service.result_history),
        results_v3(p, public_result_v3_topic, dds::Qos::Reliable, c.service.result_history),
        status(p, status_topic, dds::Qos::Latest),
        delivery_status(p, delivery_topic, dds::Qos::Latest),
        places(p, places_topic, dds::Qos::Latest),
        daemons(p, places_topic, dds::Qos::Latest, dds::Senders::OthersOnly),
        to_perception(p, worker_frame_topic, dds::Qos::Reliable),
        worker_results(p, worker_result_topic, dds::Qos::Reliable),
        events(p, event_topic, dds::Qos::Reliable),
        heartbeats(p, heartbeat_topic, dds::Qos::Heartbeat),
        arm_plans(p, public_arm_topic, dds::Qos::Reliable, c.service.result_history),
        joint_states(p, public_joint_topic, dds::Qos::RosDefault),
        to_planner_joints(p, worker_joint_topic, dds::Qos::Latest),
        map_requests(p, public_map_request_topic, dds::Qos::Reliable),
        to_planner_map_requests(p, worker_map_request_topic, dds::Qos::Reliable),
        planner_map_replies(p, worker_map_reply_topic, dds::Qos::Reliable),
        map_replies(p, public_map_reply_topic, dds::Qos::Reliable, c.service.result_history),
        waitset(p),
        mismatches(p) {
    waitset.attach(requests);
    waitset.attach(worker_results);
    waitset.attach(joint_states);
    waitset.attach(map_requests);
    waitset.attach(planner_map_replies);
    if (c.ros2.enabled) {
      ros_joint_topic = std::make_unique<dds::Topic<sensor_msgs_msg_dds__JointState_>>(
          p, ros2::dds_topic(c.ros2.joint_states_topic), dds::Scope::Domain);
      ros_joint_states =
          std::make_unique<dds::Reader<sensor_msgs_msg_dds__JointState_>>(p, *ros_joint_topic, dds::Qos::RosDefault);
    }
    waitset.attach(events);
    const auto& local = config.service.workers;
    for (const auto& name : ServiceConfig::worker_names()) {
      const bool here = std::find(local.begin(), local.end(), name) != local.end();
      // A stage left out gets one slot that waits for a worker to join (inference: more join).
      const int slots = here && name == "inference" ? config.service.inference_workers : 1;
      for (int i = 0; i < slots; ++i) workers.push_back(make_slot(name, here));
    }
    if (config.ros2.enabled) {
      ros2 = std::make_unique<Ros2FrontEnd>(p, config.ros2, waitset,
                                            [this](const std::string& what, const std::function<void()>& write) {
                                              return guarded_write([&] { return what; }, write);
                                            });
    }
  }

  WorkerSlot make_slot(const std::string& name, bool local) const {
    WorkerSlot w;
    w.name = name;
    w.stage = stage_of(name);
    w.local = local;
    w.backoff_s = config.service.restart_backoff_initial_s;
    return w;
  }

  // ---- writes ----

  /// Runs one DDS write. A failure (a reliable write that blocked past its max_blocking_time on a
  /// reader that stopped acknowledging, or any other DDS error) never ends the daemon: it is
  /// counted in the DeliveryStatus, logged at most once per service.error_log_period_s (with the
  /// number of failures not logged since), and the caller goes on serving. `what()` names what
  /// was written; it is only called on a failure.
  template <class Describe, class Write>
  bool guarded_write(Describe&& what, Write&& write) {
    try {
      write();
      return true;
    } catch (const std::exception& e) {
      ++write_errors;
      last_write_error = what() + ": " + e.what();
      uint64_t held_back = 0;
      if (error_log.allow(Clock::now(), Seconds(config.service.error_log_period_s), held_back)) {
        spdlog::error("could not publish {} (failed writes not logged since the last one: {})", last_write_error,
                      held_back);
      }
      return false;
    }
  }

  // ---- results ----

  /// How the logs name a request: the ROS 2 image it came from, or its id. (Ask before the
  /// answer is delivered: the front end forgets a request once it is answered.)
  std::string request_name(uint64_t id) const {
    if (ros2 && ros2->owns(id)) return fmt::format("ROS 2 image #{}", id & ~Ros2FrontEnd::kRequestIdBit);
    return fmt::format("request {}", id);
  }

  /// A result goes back the way its request came: the native topics (v3, v2, and v1 with its arm
  /// plans before it) or the ROS 2 front end. False when a write failed (counted; the answer is lost
  /// for that topic's readers).
  bool deliver(const graspd_v3_GraspResult& r) {
    bool ok = true;
    if (ros2 && ros2->owns(r.request_id)) {
      if (r.arm._length > 0) ros2->publish_arm_plans(r.arm._buffer[0]);  // its writes go through guarded_write
      ok = ros2->publish(r);
    } else {
      const auto on = [&](const char* topic) { return "the answer to " + request_name(r.request_id) + " on " + topic; };
      if (r.arm._length > 0) {
        guarded_write([&] { return "the arm plans of " + request_name(r.request_id) + " on " + topics::kArmPlans; },
                      [&] { arm_plans.write(r.arm._buffer[0]); });
      }
      const graspd_v1_GraspResult v1 = wire::to_v1(r);
      const graspd_v2_GraspResult v2 = wire::to_v2(r);
      ok = guarded_write([&] { return on(topics::kGraspResultV3); }, [&] { results_v3.write(r); });
      ok = guarded_write([&] { return on(topics::kGraspResultV2); }, [&] { results_v2.write(v2); }) && ok;
      ok = guarded_write([&] { return on(topics::kGraspResult); }, [&] { results.write(v1); }) && ok;
    }
    if (!ok) ++results_undelivered;
    return ok;
  }

  void publish_error(uint64_t id, int32_t sec, uint32_t nanosec, graspd_v2_ResultStatus code, const std::string& message) {
    graspd_v3_GraspResult r{};
    const std::string frame = "base";
    r.header = {{sec, nanosec}, wire::lend(frame)};
    r.request_id = id;
    r.status = code;
    r.message = wire::lend(message);
    const std::string name = request_name(id);
    const bool delivered = deliver(r);
    ++answered_error;
    spdlog::warn("{}: {}{}", name, message, delivered ? "" : " (answer not delivered)");
  }

  void answer(const RequestTracker::Request& req, graspd_v2_ResultStatus code, const std::string& message) {
    latency.add(std::chrono::duration<double, std::milli>(Clock::now() - req.received).count());
    publish_error(req.id, req.stamp_sec, req.stamp_nanosec, code, message);
  }

  void answer(const FrameQueue<HeldFrame>::Entry& e, graspd_v2_ResultStatus code, const std::string& message) {
    const auto f = e.frame.sample();
    publish_error(e.id, f.header.stamp.sec, f.header.stamp.nanosec, code, message);
  }

  /// A peer's reader or writer that cannot match graspd's on one of its topics, because of its type
  /// or its QoS, never sees graspd and graspd never sees it; say so, once per peer and topic.
  void report_mismatches() {
    for (const auto& m : mismatches.poll()) {
      spdlog::warn("the {} of {} on {} cannot be matched with graspd's {}: {}", m.peer_is_writer ? "writer" : "reader",
                   m.peer, m.topic, m.peer_is_writer ? "reader" : "writer", m.reason);
    }
  }

  // ---- the kept maps ----

  void write_map_reply(const graspd_v2_MapReply& r) {
    guarded_write([&] { return fmt::format("the answer to map request {} on {}", r.request_id, topics::kMapReply); },
                  [&] { map_replies.write(r); });
  }

  void reply_map_error(uint64_t id, const std::string& message) {
    graspd_v2_MapReply r{};
    r.request_id = id;
    r.ok = false;
    r.message = wire::lend(message);
    r.mode = wire::lend(config.perception.map);
    write_map_reply(r);
    spdlog::warn("map request {}: {}", id, message);
  }

  /// A client's map request is handled once its answer can reach the client. A client that has
  /// just started sees graspd's request reader, and writes, before graspd sees the client's reply
  /// reader; an answer written then would be lost (the replies are VOLATILE). So a request waits,
  /// up to service.request_timeout_s, for graspd's reply writer to match a reader of the client.
  void on_map_request(const graspd_v2_MapRequest& q, const std::optional<dds::ParticipantKey>& client) {
    map_requests_held.push_back({q.request_id, q.action, wire::to_string(q.stream_id), client,
                                 Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                    Seconds(config.service.request_timeout_s))});
  }

  /// Handles the held map requests whose client graspd's reply writer now reaches; drops those
  /// whose client it never reached in time (nobody could read the answer).
  void handle_held_map_requests() {
    const auto now = Clock::now();
    for (auto it = map_requests_held.begin(); it != map_requests_held.end();) {
      if (!it->client || map_replies.reaches(*it->client)) {
        graspd_v2_MapRequest q{};
        q.request_id = it->id;
        q.action = it->action;
        q.stream_id = wire::lend(it->stream_id);
        handle_map_request(q);
      } else if (now >= it->until) {
        spdlog::warn("map request {}: not answered, its client's reply reader on {} was not matched within {} s", it->id,
                     topics::kMapReply, config.service.request_timeout_s);
      } else {
        ++it;
        continue;
      }
      it = map_requests_held.erase(it);
    }
  }

  /// A map request goes to the planner, which holds the maps; it is answered at once when no
  /// planner serves, and with a timeout error when the planner does not answer in time.
  void handle_map_request(const graspd_v2_MapRequest& q) {
    const auto planner = std::find_if(workers.begin(), workers.end(), [](const auto& w) { return w.name == "planner"; });
    if (planner == workers.end() || !serving(*planner)) {
      reply_map_error(q.request_id, "graspd cannot answer it now: " +
                                        (planner == workers.end() ? std::string("no planner") : why_not_serving(*planner)));
      return;
    }
    if (!guarded_write([&] { return std::string("a map request on ") + topics::kWorkerMapRequest; },
                       [&] { to_planner_map_requests.write(q); })) {
      reply_map_error(q.request_id, "could not hand it to the planner: " + last_write_error);
      return;
    }
    map_requests_pending[q.request_id] =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(Seconds(config.service.request_timeout_s));
  }

  void on_map_reply(const graspd_v2_MapReply& r) {
    if (!map_requests_pending.erase(r.request_id)) return;  // answered already (timed out)
    write_map_reply(r);
  }

  void expire_map_requests() {
    const auto now = Clock::now();
    for (auto it = map_requests_pending.begin(); it != map_requests_pending.end();) {
      if (it->second > now) {
        ++it;
        continue;
      }
      reply_map_error(it->first, fmt::format("the planner did not answer within {} s (service.request_timeout_s)",
                                             config.service.request_timeout_s));
      it = map_requests_pending.erase(it);
    }
  }

  /// A client's joint state goes to the planner (which keeps the newest); one whose names and
  /// positions do not pair up is refused with a warning.
  void on_joint_state(const graspd_v1_JointState& j) {
    if (j.name._length != j.position._length) {
      uint64_t held_back = 0;
      if (joint_log.allow(Clock::now(), std::chrono::duration<double>(config.service.error_log_period_s), held_back)) {
        spdlog::warn("a joint state on {} with {} names and {} positions was not used: they must pair up ({} more "
                     "since the last warning)",
                     topics::kJointState, j.name._length, j.position._length, held_back);
      }
      return;
    }
    guarded_write([&] { return std::string("a joint state on ") + topics::kWorkerJointState; },
                  [&] { to_planner_joints.write(j); });
  }

  void on_worker_result(const graspd_v3_GraspResult& r) {
    auto req = tracker.complete(r.request_id);
    if (!req) {
      spdlog::debug("{}: late answer from a worker dropped (already answered)", request_name(r.request_id));
      return;
    }
    const double total_ms = std::chrono::duration<double, std::milli>(Clock::now() - req->received).count();
    latency.add(total_ms);
    // Republish with the daemon's total appended to the stage timings.
    graspd_v3_GraspResult out = r;
    std::vector<graspd_v1_StageTiming> timings(r.timings._buffer, r.timings._buffer + r.timings._length);
    const std::string total = "service_total";
    timings.push_back({wire::lend(total), total_ms});
    wire::lend(out.timings, timings);
    const std::string name = request_name(r.request_id);
    const char* lost = deliver(out) ? "" : " (answer not delivered)";
    if (r.status == graspd_v2_STATUS_OK) {
      ++answered_ok;
      spdlog::info("{}: {} grasps in {:.1f} ms{}", name, r.grasps._length, total_ms, lost);
    } else {
      ++answered_error;
      spdlog::info("{}: error answered in {:.1f} ms: {}{}", name, total_ms, wire::to_string(r.message), lost);
    }
  }

  // ---- requests ----

  static bool serving(const WorkerSlot& w) { return w.state == graspd_v1_WORKER_RUNNING && w.connected; }

  /// Why a worker does not serve ("" when it does).
  std::string why_not_serving(const WorkerSlot& w) const {
    if (!w.local && w.pid == 0) {
      return "worker " + w.name + (w.lost ? " on " + w.host + " was lost" : " has not joined") +
             ": graspd does not start it (service.workers); start graspd-" + w.name + " " +
             fmt::format("{}", fmt::join(launch.place_args(), " ")) + " on a host of the domain";
    }
    if (w.state != graspd_v1_WORKER_RUNNING) return "worker " + w.name + " is " + wire::worker_state_name(w.state);
    if (!w.connected) return "worker " + w.name + " is not connected yet";
    return "";
  }

  /// graspd is ready when each stage has a worker that serves (inference: one of its pool).
  std::string not_ready_reason() const {
    for (const auto& name : ServiceConfig::worker_names()) {
      std::string first_reason;
      bool served = false;
      for (const auto& w : workers) {
        if (w.name != name) continue;
        served = served || serving(w);
        if (first_reason.empty()) first_reason = why_not_serving(w);
      }
      if (!served) return first_reason;
    }
    if (to_perception.matched() == 0) return "perception has not subscribed yet";
    return "";
  }

  /// An inference worker a request may be given: it serves, and its instance (its frame topic) is known.
  static bool assignable(const WorkerSlot& w) { return w.stage == Stage::Inference && serving(w) && w.instance != 0; }

  /// The inference worker a new request goes to: of those that serve, the one holding the fewest
  /// requests, and of those the one given a request longest ago. Null when none serves.
  WorkerSlot* least_loaded_inference() {
    WorkerSlot* best = nullptr;
    size_t best_load = 0;
    for (auto& w : workers) {
      if (!assignable(w)) continue;
      const size_t load = tracker.assigned_to(w.instance);
      if (!best || load < best_load || (load == best_load && w.last_assigned < best->last_assigned)) {
        best = &w;
        best_load = load;
      }
    }
    return best;
  }

  size_t inference_serving() const {
    return static_cast<size_t>(std::count_if(workers.begin(), workers.end(), assignable));
  }

  void on_native_request(const graspd_v1_DepthFrame& f) {
    if (f.request_id & Ros2FrontEnd::kRequestIdBit) {
      ++received;
      publish_error(f.request_id, f.header.stamp.sec, f.header.stamp.nanosec, graspd_v2_STATUS_INVALID_FRAME,
                    "request ids with bit 63 set are reserved for graspd's ROS 2 front end");
      return;
    }
    on_request(f);
  }

  /// Requests graspd holds: handed to the workers or waiting for room (service.max_in_flight).
  size_t held() const { return tracker.in_flight() + waiting.size(); }

  /// A request joins the line (docs/service.md "Overload"): refused when graspd is not ready or
  /// holds service.max_in_flight requests; a newer frame of a stream with one waiting replaces that
  /// one, which is answered "skipped" (never refused: it holds nothing more).
  void on_request(const graspd_v1_DepthFrame& f) {
    ++received;
    const uint64_t id = f.request_id;
    const std::string why = not_ready_reason();
    if (!why.empty()) {
      publish_error(id, f.header.stamp.sec, f.header.stamp.nanosec, graspd_v2_STATUS_UNAVAILABLE,
                    "graspd is not ready: " + why);
      return;
    }
    if (tracker.contains(id) || waiting.contains(id)) {
      publish_error(id, f.header.stamp.sec, f.header.stamp.nanosec, graspd_v2_STATUS_INVALID_FRAME,
                    "request id " + std::to_string(id) + " is already in flight");
      return;
    }
    const std::string stream = wire::to_string(f.stream_id);
    if (!waiting.waiting(stream) && held() >= static_cast<size_t>(config.service.max_in_flight)) {
      publish_error(id, f.header.stamp.sec, f.header.stamp.nanosec, graspd_v2_STATUS_UNAVAILABLE,
                    fmt::format("graspd is overloaded: it holds {} requests (service.max_in_flight), {} of them "
                                "waiting for the pipeline; send fewer frames or give them a stream_id (a newer frame "
                                "of a stream replaces the one waiting)",
                                held(), waiting.size()));
      return;
    }
    const auto now = Clock::now();
    auto replaced = waiting.push({id, stream, now,
                                  now + std::chrono::duration_cast<Clock::duration>(
                                            Seconds(config.service.request_timeout_s)),
                                  HeldFrame(f)});
    if (replaced) {
      ++skipped;
      answer(*replaced, graspd_v2_STATUS_SKIPPED,
             fmt::format("skipped: replaced by {}, a newer frame of stream '{}', before graspd could serve it",
                         request_name(id), stream));
    }
    dispatch();
  }

  /// Hands waiting requests to perception while the pipeline has room (service.pipeline_depth per
  /// inference worker that serves), oldest turn first, each assigned to the least-loaded inference
  /// worker.
  void dispatch() {
    while (!waiting.empty() && not_ready_reason().empty() &&
           tracker.in_flight() < static_cast<size_t>(config.service.pipeline_depth) * inference_serving()) {
      WorkerSlot* inference = least_loaded_inference();
      if (!inference) return;
      auto e = waiting.pop();
      const auto f = e->frame.sample();
      tracker.add(e->id, e->received, e->deadline, f.header.stamp.sec, f.header.stamp.nanosec);
      tracker.assign(e->id, inference->instance);
      inference->last_assigned = Clock::now();
      graspd_v1_WorkerFrame wf{};
      wf.inference = inference->instance;
      wf.frame = f;
      if (!guarded_write([&] { return request_name(e->id) + " to perception"; }, [&] { to_perception.write(wf); })) {
        if (auto req = tracker.complete(e->id)) {
          answer(*req, graspd_v2_STATUS_UNAVAILABLE, "could not hand the frame to perception: " + last_write_error);
        }
        continue;
      }
      spdlog::debug("{}: {}x{} {} frame forwarded", request_name(e->id), f.width, f.height,
                    wire::to_string(f.encoding));
    }
  }

  // ---- supervision ----

  void spawn(WorkerSlot& w) {
    std::vector<std::string> args = launch.place_args();
    args.insert(args.end(), {"--log-level", launch.log_level});
    if (!launch.config_file.empty()) {
      args.push_back("--config");
      args.push_back(launch.config_file);
    }
    const std::string path = launch.directory + "/graspd-" + w.name;
    // Under DDS Security each worker authenticates as itself (deploy/secure/, docs/security.md).
    w.process = std::make_unique<ChildProcess>(path, args, std::vector<std::string>{"GRASPD_IDENTITY=" + w.name});
    w.state = graspd_v1_WORKER_STARTING;
    w.started = Clock::now();
    w.last_heartbeat = w.started;
    w.connected = false;
    w.heard = false;
    spdlog::info("started {} (pid {})", path, w.process->pid());
  }

  /// The requests a worker takes with it when it dies: those at its stage or before (they would
  /// reach it next); of a pool's inference worker, only those assigned to it.
  std::vector<RequestTracker::Request> lost_with(const WorkerSlot& w) {
    if (w.stage != Stage::Inference) return tracker.fail_up_to(w.stage);
    if (w.instance == 0) return {};  // never heard from: nothing was assigned to it
    return tracker.fail_assigned(w.instance);
  }

  void on_death(WorkerSlot& w, const std::string& how) {
    spdlog::error("worker {} (pid {}) {}; restarting in {:.1f} s", w.name, w.process->pid(), how, w.backoff_s);
    for (const auto& req : lost_with(w)) {
      answer(req, graspd_v2_STATUS_WORKER_FAILED, "worker " + w.name + " " + how + " while the request was in flight");
    }
    w.process.reset();
    w.instance = 0;
    w.heard = false;
    w.state = graspd_v1_WORKER_RESTARTING;
    w.connected = false;
    w.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(Seconds(w.backoff_s));
    w.backoff_s = std::min(2 * w.backoff_s, config.service.restart_backoff_max_s);
  }

  /// A remote worker whose heartbeats stopped: its requests are answered, and the stage waits for
  /// a worker to join (it may be this one again, once its heartbeats come back).
  void on_lost(WorkerSlot& w) {
    const std::string how = fmt::format("on {} (pid {}) sent no heartbeat for {:.1f} s", w.host, w.pid,
                                        config.service.heartbeat_timeout_s);
    spdlog::error("worker {} {}: lost; graspd did not start it and does not restart it: waiting for a worker {} to "
                  "join on {}",
                  w.name, how, w.name, launch.where());
    for (const auto& req : lost_with(w)) {
      answer(req, graspd_v2_STATUS_WORKER_FAILED, "worker " + w.name + " " + how + " while the request was in flight");
    }
    w.pid = 0;
    w.instance = 0;
    w.lost = true;
    w.heard = false;
    w.connected = false;
    w.state = graspd_v1_WORKER_STOPPED;
  }

  void supervise() {
    const auto now = Clock::now();
    for (auto& w : workers) {
      if (!w.local) {
        if (w.pid != 0 && now - w.last_heartbeat > Seconds(config.service.heartbeat_timeout_s)) on_lost(w);
        continue;
      }
      if (w.process) {
        if (auto how = w.process->poll()) {
          on_death(w, *how);
          continue;
        }
        // A starting worker has until its first heartbeat service.startup_timeout_s (it loads
        // its configuration, joins the domain, matches its topics); a running one
        // service.heartbeat_timeout_s between heartbeats.
        const bool starting = w.state == graspd_v1_WORKER_STARTING && w.last_heartbeat == w.started;
        const double limit = starting ? config.service.startup_timeout_s : config.service.heartbeat_timeout_s;
        if (now - w.last_heartbeat > Seconds(limit)) {
          spdlog::error("worker {} sent no heartbeat for {:.1f} s{}: killing it", w.name, limit,
                        starting ? " since it was started" : "");
          w.process->signal(SIGKILL);
          continue;  // reaped and restarted on the next pass
        }
        if (w.state == graspd_v1_WORKER_RUNNING && now - w.started > Seconds(config.service.stable_after_s)) {
          w.backoff_s = config.service.restart_backoff_initial_s;
        }
      } else if (w.state == graspd_v1_WORKER_RESTARTING && now >= w.restart_at) {
        ++w.restarts;
        spawn(w);
      }
    }
  }

  /// The slot a heartbeat belongs to: the local child of that pid, the remote worker of that
  /// instance, or, for a process not yet in the service, the slot it joins. A process joins only a
  /// stage left out of service.workers: a free slot of it (none joined, or the one there was lost),
  /// or for inference a new one of the pool. Null for a heartbeat graspd does not use.
  WorkerSlot* slot_of(const graspd_v1_Heartbeat& h, const std::string& name, const std::string& host) {
    bool stage_is_remote = false;
    WorkerSlot* free_slot = nullptr;
    const WorkerSlot* serving_slot = nullptr;
    for (auto& w : workers) {
      if (w.name != name) continue;
      if (w.local && w.process && w.process->pid() == h.pid && host == this_host) return &w;
      if (w.local) continue;
      stage_is_remote = true;
      if (w.pid != 0 && w.instance == h.instance) return &w;
      if (w.pid == 0 && !free_slot) free_slot = &w;
      if (w.pid != 0) serving_slot = &w;
    }
    if (!stage_is_remote) return nullptr;  // a stage started here takes no other process
    if (!free_slot && name == "inference") {
      // A pool member more: after the last inference slot, so that the status lists them together.
      auto last = std::find_if(workers.rbegin(), workers.rend(), [](const WorkerSlot& w) {
        return w.stage == Stage::Inference;
      });
      free_slot = &*workers.insert(last.base(), make_slot(name, false));
    }
    if (!free_slot) {
      uint64_t held_back = 0;
      if (extra_worker_log.allow(Clock::now(), Seconds(config.service.error_log_period_s), held_back)) {
        spdlog::warn("a second worker {} on {} (pid {}) sends heartbeats while the one on {} (pid {}) serves: it is "
                     "ignored until that one's heartbeats stop, but it reads that stage's frames too; run one "
                     "{} worker ({} more since the last warning)",
                     name, host, h.pid, serving_slot->host, serving_slot->pid, name, held_back);
      }
      return nullptr;
    }
    WorkerSlot& w = *free_slot;
    spdlog::info("worker {} joined from {} (pid {}){}", name, host, h.pid, w.lost ? ", replacing one lost" : "");
    w.pid = h.pid;
    w.host = host;
    w.instance = h.instance;
    w.lost = false;
    w.connected = false;
    w.state = graspd_v1_WORKER_STARTING;
    w.started = Clock::now();
    return &w;
  }

  void on_heartbeat(const graspd_v1_Heartbeat& h) {
    const std::string name = wire::to_string(h.worker), host = wire::to_string(h.host);
    WorkerSlot* slot = slot_of(h, name, host);
    if (!slot) return;
    WorkerSlot& w = *slot;
    w.heard = true;
    w.instance = h.instance;
    w.last_heartbeat = Clock::now();
    w.connected = h.connected;
    w.served = h.frames_served;
    w.errors = h.errors;
    w.p50 = h.latency_p50_ms;
    w.p99 = h.latency_p99_ms;
    if (w.stage == Stage::Inference) {  // "proposer\tmodel"
      const std::string detail = wire::to_string(h.detail);
      const auto tab = detail.find('\t');
      proposer = detail.substr(0, tab);
      model = tab == std::string::npos ? "" : detail.substr(tab + 1);
    }
    if (w.state == graspd_v1_WORKER_STARTING && h.connected) {
      w.state = graspd_v1_WORKER_RUNNING;
      if (w.local) {
        spdlog::info("worker {} (pid {}) is running", w.name, h.pid);
      } else {
        spdlog::info("worker {} on {} (pid {}) is running", w.name, host, h.pid);
      }
    }
  }

  void publish_status() {
    std::vector<graspd_v1_WorkerStatus> ws;
    for (const auto& w : workers) {
      graspd_v1_WorkerStatus s{};
      s.name = wire::lend(w.name);
      s.state = w.state;
      s.pid = w.current_pid();
      s.restarts = w.restarts;
      s.frames_served = w.served;
      s.errors = w.errors;
      s.latency_p50_ms = w.p50;
      s.latency_p99_ms = w.p99;
      ws.push_back(s);
    }
    graspd_v1_ServiceStatus s{};
    const std::string frame = "base", ver = version();
    s.header = {now_stamp(), wire::lend(frame)};
    s.version = wire::lend(ver);
    s.uptime_s = Seconds(Clock::now() - start_time).count();
    s.ready = not_ready_reason().empty();
    wire::lend(s.workers, ws);
    s.requests_received = received;
    s.results_ok = answered_ok;
    s.results_error = answered_error;
    s.in_flight = static_cast<uint32_t>(held());
    s.latency_p50_ms = latency.percentile(0.5);
    s.latency_p99_ms = latency.percentile(0.99);
    s.proposer = wire::lend(proposer);
    s.model = wire::lend(model);
    guarded_write([] { return std::string("the status on ") + topics::kServiceStatus; }, [&] { status.write(s); });
    // Right after: clients read them together.
    graspd_v1_DeliveryStatus d{};
    d.header = s.header;
    d.write_errors = write_errors;
    d.results_undelivered = results_undelivered;
    d.last_error = wire::lend(last_write_error);
    guarded_write([] { return std::string("the delivery status on ") + topics::kDeliveryStatus; },
                  [&] { delivery_status.write(d); });
    publish_places(s.header);
    if (ros2) ros2->publish_status();
  }

  /// Where the workers run (graspd/v1/workers), in the status's order.
  void publish_places(const graspd_v1_FrameHeader& header) {
    const auto now = Clock::now();
    std::vector<graspd_v1_WorkerPlace> ws;
    for (const auto& w : workers) {
      graspd_v1_WorkerPlace p{};
      p.name = wire::lend(w.name);
      p.origin = w.local ? graspd_v1_WORKER_LOCAL : graspd_v1_WORKER_REMOTE;
      p.host = wire::lend(w.local ? this_host : w.host);
      p.pid = w.current_pid();
      p.in_flight = w.stage == Stage::Inference && w.instance != 0
                        ? static_cast<uint32_t>(tracker.assigned_to(w.instance))
                        : 0;
      p.lost = w.lost;
      p.heartbeat_age_s = w.heard ? Seconds(now - w.last_heartbeat).count() : -1.0;
      ws.push_back(p);
    }
    graspd_v1_WorkerPlaces out{};
    out.header = header;
    out.daemon_host = wire::lend(this_host);
    out.daemon_pid = static_cast<int32_t>(getpid());
    wire::lend(out.workers, ws);
    guarded_write([] { return std::string("the workers' places on ") + topics::kWorkerPlaces; },
                  [&] { places.write(out); });
  }

  /// Another daemon's places (`daemons` takes none of our own): that daemon has our service name.
  void on_daemon_places(const graspd_v1_WorkerPlaces& d) {
    const std::string host = d.daemon_host ? d.daemon_host : "";
    uint64_t held_back = 0;
    if (other_daemon_log.allow(Clock::now(), Seconds(config.service.error_log_period_s), held_back)) {
      spdlog::error("another graspd (on {}, pid {}) serves {} too: both answer every request and share the "
                    "workers that join; give each daemon its own --service (docs/deploy.md \"Several daemons on "
                    "one domain\") ({} more since the last error)",
                    host, d.daemon_pid, launch.where(), held_back);
    }
  }

  void run() {
    std::string remote;
    for (auto& w : workers) {
      if (w.local) {
        spawn(w);
      } else {
        remote += (remote.empty() ? "" : ", ") + w.name;
      }
    }
    if (!remote.empty()) {
      spdlog::info("not started here (service.workers): {}; graspd is ready once each has joined from a host of "
                   "{}",
                   remote, launch.where());
    }
    bool was_ready = false;
    while (!shutdown_requested()) {
      waitset.wait(std::chrono::milliseconds(20));
      heartbeats.take_each([&](const graspd_v1_Heartbeat& h) { on_heartbeat(h); });
      events.take_each([&](const graspd_v1_StageEvent& e) { tracker.advance(e.request_id, stage_of(wire::to_string(e.worker))); });
      joint_states.take_each([&](const graspd_v1_JointState& j) { on_joint_state(j); });
      if (ros_joint_states) {
        ros_joint_states->take_each([&](const sensor_msgs_msg_dds__JointState_& j) {
          graspd_v1_JointState native{};
          native.header.stamp = {j.header.stamp.sec, j.header.stamp.nanosec};
          native.header.frame_id = j.header.frame_id;
          native.name = j.name;
          native.position = j.position;
          on_joint_state(native);
        });
      }
      worker_results.take_each([&](const graspd_v3_GraspResult& r) { on_worker_result(r); });
      map_requests.take_each_with_sender(
          [&](const graspd_v2_MapRequest& q, const std::optional<dds::ParticipantKey>& client) { on_map_request(q, client); });
      handle_held_map_requests();
      planner_map_replies.take_each([&](const graspd_v2_MapReply& r) { on_map_reply(r); });
      expire_map_requests();
      daemons.take_each([&](const graspd_v1_WorkerPlaces& d) { on_daemon_places(d); });
      requests.take_each([&](const graspd_v1_DepthFrame& f) { on_native_request(f); });
      if (ros2) {
        // Images the front end answered itself count as requests answered with an error.
        const auto polled = ros2->poll(Clock::now(), [&](const graspd_v1_DepthFrame& f) { on_request(f); });
        received += polled.rejected;
        answered_error += polled.rejected;
      }
      // Again right before the heartbeat deadlines are checked: a write that blocked above (a
      // client that stopped acknowledging) must not make a healthy worker look hung.
      heartbeats.take_each([&](const graspd_v1_Heartbeat& h) { on_heartbeat(h); });
      supervise();
      for (const auto& req : tracker.expire(Clock::now())) {
        answer(req, graspd_v2_STATUS_TIMEOUT,
               fmt::format("no result within {} s (service.request_timeout_s)", config.service.request_timeout_s));
      }
      for (const auto& e : waiting.expire(Clock::now())) {
        answer(e, graspd_v2_STATUS_TIMEOUT,
               fmt::format("no result within {} s (service.request_timeout_s): it waited for the pipeline all that "
                           "time",
                           config.service.request_timeout_s));
      }
      dispatch();  // results freed room, or graspd is ready again
      const bool ready = not_ready_reason().empty();
      if (ready != was_ready) {
        spdlog::info(ready ? "graspd is ready on {}" : "graspd is not ready on {}: {}", launch.where(),
                     not_ready_reason());
        was_ready = ready;
        last_status = {};
      }
      // Periodically, and soon after the counters change (at most every 100 ms).
      const auto since = Clock::now() - last_status;
      const bool changed = received + answered_ok + answered_error + write_errors != status_counted;
      if (since > Seconds(config.service.status_period_s) || (changed && since > std::chrono::milliseconds(100))) {
        status_counted = received + answered_ok + answered_error + write_errors;
        report_mismatches();
        publish_status();
        last_status = Clock::now();
      }
    }
    spdlog::info("graspd stopping (signal {}): stopping workers", shutdown_signal());
    for (auto& w : workers) {
      if (w.process) {
        spdlog::info("worker {} (pid {}) {}", w.name, w.process->pid(), w.process->stop(std::chrono::milliseconds(3000)));
        w.process.reset();
      } else if (!w.local && w.pid != 0) {
        spdlog::info("worker {} on {} (pid {}) was not started here: it keeps running", w.name, w.host, w.pid);
      }
      w.state = graspd_v1_WORKER_STOPPED;
    }
    for (const auto& req : tracker.drain()) answer(req, graspd_v2_STATUS_UNAVAILABLE, "graspd is shutting down");
    for (const auto& e : waiting.drain()) answer(e, graspd_v2_STATUS_UNAVAILABLE, "graspd is shutting down");
    publish_status();
  }
};

std::string WorkerLaunch::where() const { return place_text(domain_id, service); }

std::vector<std::string> WorkerLaunch::place_args() const { return graspd::place_args(domain_id, service); }

Daemon::Daemon(dds::Participant& participant, const Config& config, WorkerLaunch launch)
    : impl_(std::make_unique<Impl>(participant, config, std::move(launch))) {}
Daemon::~Daemon() = default;
void Daemon::run() { impl_->run(); }

}  // namespace graspd::service
