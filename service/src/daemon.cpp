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

#include "graspd/common/endpoints.hpp"
#include "graspd/common/latency.hpp"
#include "graspd/common/log_limiter.hpp"
#include "graspd/common/peer_mismatch.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/common/stages.hpp"
#include "graspd/common/topics.hpp"
#include "graspd/common/worker.hpp"
#include "graspd/service/dispatcher.hpp"
#include "graspd/service/status.hpp"
#include "graspd/service/supervisor.hpp"
#include "graspd/ros2/names.hpp"
#include "daemon_wire.hpp"
#include "held_frame.hpp"
#include "ros2_front_end.hpp"

namespace graspd::service {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

/// The daemon's loop wakes at least this often (heartbeat deadlines, timeouts, the status).
constexpr std::chrono::milliseconds kLoopPeriod{20};

}  // namespace

struct Daemon::Impl {
  const Config& config;
  const Clock::time_point start_time = Clock::now();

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
  std::unique_ptr<dds::Reader<sensor_msgs_msg_dds__JointState_>> ros_joint_states;
  dds::WaitSet waitset;
  dds::MismatchWatch mismatches;  // peers whose endpoints cannot match ours: logged once each

  Supervisor supervisor;
  Dispatcher<HeldFrame> dispatcher;
  LatencyWindow latency;
  ServiceCounters counters;
  StatusSchedule status_schedule;
  std::unique_ptr<Ros2FrontEnd> ros2;  // ros2.enabled
  // Failed DDS writes (DeliveryStatus): counted, logged at most every service.error_log_period_s.
  LogLimiter error_log;
  LogLimiter joint_log;  // malformed joint states
  LogLimiter other_daemon_log;  // another daemon of the same service
  // Frames replaced by a newer one of their stream: expected whenever a camera streams faster than
  // graspd serves, so one is logged per service.error_log_period_s with the count of the others.
  LogLimiter skipped_log;

  Impl(dds::Participant& p, const Config& c, WorkerLaunch l)
      : config(c),
        requests(p, endpoints::depth_frame()),
        results(p, endpoints::grasp_result(c.service.result_history)),
        results_v2(p, endpoints::grasp_result_v2(c.service.result_history)),
        results_v3(p, endpoints::grasp_result_v3(c.service.result_history)),
        status(p, endpoints::service_status()),
        delivery_status(p, endpoints::delivery_status()),
        places(p, endpoints::worker_places()),
        daemons(p, endpoints::other_daemons_places()),
        to_perception(p, endpoints::worker_frame()),
        worker_results(p, endpoints::worker_result()),
        events(p, endpoints::stage_event()),
        heartbeats(p, endpoints::heartbeat()),
        arm_plans(p, endpoints::arm_plans(c.service.result_history)),
        joint_states(p, endpoints::joint_state_reader()),
        to_planner_joints(p, endpoints::worker_joint_state()),
        map_requests(p, endpoints::map_request()),
        to_planner_map_requests(p, endpoints::worker_map_request()),
        planner_map_replies(p, endpoints::worker_map_reply()),
        map_replies(p, endpoints::map_reply(c.service.result_history)),
        waitset(p),
        mismatches(p),
        supervisor(c.service, std::move(l), host_name(),
                   [this](const WorkerSlot& w, const std::string& how) { dispatcher.worker_failed(w, how); }),
        dispatcher(c.service, [this](const ErrorAnswer& a) { answer(a); },
                   [this](uint64_t id, const HeldFrame& frame, uint64_t inference) {
                     return hand_to_perception(id, frame, inference);
                   },
                   [this](uint64_t id) { return request_name(id); }),
        status_schedule(c.service.status_period_s) {
    waitset.attach(requests);
    waitset.attach(worker_results);
    waitset.attach(joint_states);
    waitset.attach(map_requests);
    waitset.attach(planner_map_replies);
    if (c.ros2.enabled) {
      ros_joint_states = std::make_unique<dds::Reader<sensor_msgs_msg_dds__JointState_>>(
          p, dds::EndpointSpec{ros2::dds_topic(c.ros2.joint_states_topic), dds::Qos::RosDefault, dds::Scope::Domain});
    }
    waitset.attach(events);
    if (config.ros2.enabled) {
      ros2 = std::make_unique<Ros2FrontEnd>(p, config.ros2, waitset,
                                            [this](const std::string& what, const std::function<void()>& write) {
                                              return guarded_write([&] { return what; }, write);
                                            });
    }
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
      ++counters.write_errors;
      counters.last_write_error = what() + ": " + e.what();
      uint64_t held_back = 0;
      if (error_log.allow(Clock::now(), Seconds(config.service.error_log_period_s), held_back)) {
        spdlog::error("could not publish {} (failed writes not logged since the last one: {})",
                      counters.last_write_error, held_back);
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
    if (!ok) ++counters.results_undelivered;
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
    ++counters.answered_error;
    const char* undelivered = delivered ? "" : " (answer not delivered)";
    uint64_t held_back = 0;
    if (code != graspd_v2_STATUS_SKIPPED) {
      spdlog::warn("{}: {}{}", name, message, undelivered);
    } else if (skipped_log.allow(Clock::now(), Seconds(config.service.error_log_period_s), held_back)) {
      spdlog::warn("{}: {}{} (frames skipped and not logged since the last one: {})", name, message, undelivered,
                   held_back);
    } else {
      spdlog::debug("{}: {}{}", name, message, undelivered);
    }
  }

  void answer(const ErrorAnswer& a) {
    if (a.received) latency.add(std::chrono::duration<double, std::milli>(Clock::now() - *a.received).count());
    publish_error(a.id, a.stamp_sec, a.stamp_nanosec, to_wire(a.code), a.message);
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
    const auto& workers = supervisor.workers();
    const auto planner =
        std::find_if(workers.begin(), workers.end(), [](const auto& w) { return w.name == to_string(Worker::Planner); });
    if (planner == workers.end() || !planner->serving()) {
      reply_map_error(q.request_id, "graspd cannot answer it now: " + (planner == workers.end()
                                                                          ? std::string("no planner")
                                                                          : supervisor.why_not_serving(*planner)));
      return;
    }
    if (!guarded_write([&] { return std::string("a map request on ") + topics::kWorkerMapRequest; },
                       [&] { to_planner_map_requests.write(q); })) {
      reply_map_error(q.request_id, "could not hand it to the planner: " + counters.last_write_error);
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
    auto req = dispatcher.complete(r.request_id);
    if (!req) {
      spdlog::debug("{}: late answer from a worker dropped (already answered)", request_name(r.request_id));
      return;
    }
    const double total_ms = std::chrono::duration<double, std::milli>(Clock::now() - req->received).count();
    latency.add(total_ms);
    // Republish with the daemon's total appended to the stage timings.
    graspd_v3_GraspResult out = r;
    std::vector<graspd_v1_StageTiming> timings(r.timings._buffer, r.timings._buffer + r.timings._length);
    const std::string total = to_string(Timing::Total);
    timings.push_back({wire::lend(total), total_ms});
    wire::lend(out.timings, timings);
    const std::string name = request_name(r.request_id);
    const char* lost = deliver(out) ? "" : " (answer not delivered)";
    if (r.status == graspd_v2_STATUS_OK) {
      ++counters.answered_ok;
      spdlog::info("{}: {} grasps in {:.1f} ms{}", name, r.grasps._length, total_ms, lost);
    } else {
      ++counters.answered_error;
      spdlog::info("{}: error answered in {:.1f} ms: {}{}", name, total_ms, wire::to_string(r.message), lost);
    }
  }

  // ---- requests ----

  /// graspd is ready when each stage has a worker that serves and perception reads its frames.
  std::string not_ready_reason() const {
    std::string why = supervisor.not_ready_reason();
    if (why.empty() && to_perception.matched() == 0) why = "perception has not subscribed yet";
    return why;
  }

  void on_native_request(const graspd_v1_DepthFrame& f) {
    if (f.request_id & Ros2FrontEnd::kRequestIdBit) {
      ++counters.received;
      publish_error(f.request_id, f.header.stamp.sec, f.header.stamp.nanosec, graspd_v2_STATUS_INVALID_FRAME,
                    "request ids with bit 63 set are reserved for graspd's ROS 2 front end");
      return;
    }
    on_request(f);
  }

  /// A request joins the dispatcher's line, which hands it on when the pipeline has room.
  void on_request(const graspd_v1_DepthFrame& f) {
    ++counters.received;
    dispatcher.admit(f.request_id, wire::to_string(f.stream_id), f.header.stamp.sec, f.header.stamp.nanosec,
                     [&f] { return HeldFrame(f); }, not_ready_reason(), Clock::now());
    dispatch();
  }

  void dispatch() {
    dispatcher.dispatch(supervisor, [this] { return not_ready_reason().empty(); }, Clock::now());
  }

  /// "" when the frame went to perception, else why not.
  std::string hand_to_perception(uint64_t id, const HeldFrame& frame, uint64_t inference) {
    graspd_v1_WorkerFrame wf{};
    wf.inference = inference;
    wf.frame = frame.sample();
    if (!guarded_write([&] { return request_name(id) + " to perception"; }, [&] { to_perception.write(wf); })) {
      return counters.last_write_error;
    }
    spdlog::debug("{}: {}x{} {} frame forwarded", request_name(id), wf.frame.width, wf.frame.height,
                  wire::to_string(wf.frame.encoding));
    return "";
  }

  // ---- status ----

  void publish_status() {
    const auto now = Clock::now();
    const std::vector<WorkerReport> workers =
        report_workers(supervisor, [this](uint64_t instance) { return dispatcher.assigned_to(instance); }, now);
    std::vector<graspd_v1_WorkerStatus> ws;
    std::vector<graspd_v1_WorkerPlace> places_of;
    for (const auto& w : workers) {
      ws.push_back({wire::lend(w.name), to_wire(w.state), w.pid, w.restarts, w.frames_served, w.errors,
                    w.latency_p50_ms, w.latency_p99_ms});
      places_of.push_back({wire::lend(w.name), w.local ? graspd_v1_WORKER_LOCAL : graspd_v1_WORKER_REMOTE,
                           wire::lend(w.host), w.pid, w.in_flight, w.lost, w.heartbeat_age_s});
    }
    graspd_v1_ServiceStatus s{};
    const std::string frame = "base", ver = version();
    s.header = {now_stamp(), wire::lend(frame)};
    s.version = wire::lend(ver);
    s.uptime_s = Seconds(now - start_time).count();
    s.ready = not_ready_reason().empty();
    wire::lend(s.workers, ws);
    s.requests_received = counters.received;
    s.results_ok = counters.answered_ok;
    s.results_error = counters.answered_error;
    s.in_flight = static_cast<uint32_t>(dispatcher.held());
    s.latency_p50_ms = latency.percentile(0.5);
    s.latency_p99_ms = latency.percentile(0.99);
    s.proposer = wire::lend(supervisor.proposer());
    s.model = wire::lend(supervisor.model());
    guarded_write([] { return std::string("the status on ") + topics::kServiceStatus; }, [&] { status.write(s); });
    // Right after: clients read them together.
    graspd_v1_DeliveryStatus d{};
    d.header = s.header;
    d.write_errors = counters.write_errors;
    d.results_undelivered = counters.results_undelivered;
    d.last_error = wire::lend(counters.last_write_error);
    guarded_write([] { return std::string("the delivery status on ") + topics::kDeliveryStatus; },
                  [&] { delivery_status.write(d); });
    // Where the workers run (graspd/v1/workers), in the status's order.
    graspd_v1_WorkerPlaces out{};
    out.header = s.header;
    out.daemon_host = wire::lend(supervisor.this_host());
    out.daemon_pid = static_cast<int32_t>(getpid());
    wire::lend(out.workers, places_of);
    guarded_write([] { return std::string("the workers' places on ") + topics::kWorkerPlaces; },
                  [&] { places.write(out); });
    if (ros2) ros2->publish_status();
  }

  /// Another daemon's places (`daemons` takes none of our own): that daemon has our service name.
  void on_daemon_places(const graspd_v1_WorkerPlaces& d) {
    const std::string host = d.daemon_host ? d.daemon_host : "";
    uint64_t held_back = 0;
    if (other_daemon_log.allow(Clock::now(), Seconds(config.service.error_log_period_s), held_back)) {
      spdlog::error("another graspd (on {}, pid {}) serves {} too: both answer every request and share the "
                    "workers that join; give each daemon its own --service (docs/deploy.md \"Several daemons on "
                    "one domain\") ({} more since the last error)",
                    host, d.daemon_pid, supervisor.launch().where(), held_back);
    }
  }

  void run() {
    supervisor.start(Clock::now());
    bool was_ready = false;
    while (!shutdown_requested()) {
      waitset.wait(kLoopPeriod);
      heartbeats.take_each([&](const graspd_v1_Heartbeat& h) { supervisor.on_heartbeat(from_wire(h), Clock::now()); });
      events.take_each([&](const graspd_v1_StageEvent& e) {
        if (const auto worker = wire::from_wire(e.worker)) dispatcher.advance(e.request_id, stage_of(*worker));
      });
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
        counters.received += polled.rejected;
        counters.answered_error += polled.rejected;
      }
      // Again right before the heartbeat deadlines are checked: a write that blocked above (a
      // client that stopped acknowledging) must not make a healthy worker look hung.
      heartbeats.take_each([&](const graspd_v1_Heartbeat& h) { supervisor.on_heartbeat(from_wire(h), Clock::now()); });
      supervisor.supervise(Clock::now());
      dispatcher.expire(Clock::now());
      dispatch();  // results freed room, or graspd is ready again
      const bool ready = not_ready_reason().empty();
      if (ready != was_ready) {
        spdlog::info(ready ? "graspd is ready on {}" : "graspd is not ready on {}: {}", supervisor.launch().where(),
                     not_ready_reason());
        was_ready = ready;
        status_schedule.reset();
      }
      // Periodically, and soon after the counters change.
      if (status_schedule.due(Clock::now(), counters.total())) {
        status_schedule.published(Clock::now(), counters.total());
        report_mismatches();
        publish_status();
      }
    }
    spdlog::info("graspd stopping (signal {}): stopping workers", shutdown_signal());
    supervisor.stop();
    dispatcher.drain("graspd is shutting down");
    publish_status();
  }
};

Daemon::Daemon(dds::Participant& participant, const Config& config, WorkerLaunch launch)
    : impl_(std::make_unique<Impl>(participant, config, std::move(launch))) {}
Daemon::~Daemon() = default;
void Daemon::run() { impl_->run(); }

}  // namespace graspd::service
