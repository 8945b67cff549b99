#include "graspd/bench/live.hpp"

#include <chrono>
#include <optional>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "graspd/client/client.hpp"
#include "graspd/common/dds.hpp"
#include "graspd/common/endpoints.hpp"
#include "graspd/common/geometry.hpp"
#include "graspd/common/grasp_wire.hpp"
#include "graspd/common/stages.hpp"
#include "graspd/common/wire.hpp"

namespace graspd::bench {
namespace {

using Clock = std::chrono::steady_clock;

const char* outcome_name(graspd_v1_sim_ExecutionOutcome o) {
  switch (o) {
    case graspd_v1_sim_OUTCOME_SUCCESS: return "success";
    case graspd_v1_sim_OUTCOME_APPROACH_COLLIDES: return "approach collides";
    case graspd_v1_sim_OUTCOME_FAILED_TO_GRASP: return "failed to grasp";
    case graspd_v1_sim_OUTCOME_GRASPED_FURNITURE: return "grasped furniture";
    case graspd_v1_sim_OUTCOME_RETREAT_COLLIDES: return "retreat collides";
    case graspd_v1_sim_OUTCOME_ERROR: return "execution error";
    case graspd_v1_sim_OUTCOME_TRIAL_OVERRUN: return "trial overrun";
    case graspd_v1_sim_OUTCOME_UNREACHABLE: return "unreachable";
    case graspd_v1_sim_OUTCOME_ARM_COLLIDES: return "arm collides";
  }
  return "execution error";
}

/// A trajectory of the client's result as an ExecuteGrasp carries it (lending its memory).
struct WireTrajectory {
  explicit WireTrajectory(const formats::TrajectoryInfo& t) : info(t) {
    for (const auto& n : info.joint_names) names.push_back(wire::lend(n));
    for (const auto& p : info.points) {
      graspd_v1_TrajectoryPoint w{};
      w.time_from_start = p.time;
      wire::lend(w.positions, p.positions);
      wire::lend(w.velocities, p.velocities);
      points.push_back(w);
    }
  }
  WireTrajectory(const WireTrajectory&) = delete;
  WireTrajectory& operator=(const WireTrajectory&) = delete;
  graspd_v1_JointTrajectory sample() const {
    graspd_v1_JointTrajectory t{};
    wire::lend(t.joint_names, names);
    wire::lend(t.points, points);
    return t;
  }
  const formats::TrajectoryInfo info;  ///< a copy: the sample lends its memory
  std::vector<char*> names;
  std::vector<graspd_v1_TrajectoryPoint> points;
};

/// What the benchmark keeps of a SceneState.
struct State {
  std::string kind;
  std::map<int, std::string> shapes;
  int visible = 0;
  uint64_t request_id = 0;
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
  cv::Mat1w depth_mm, mask;
  int views_sent = 0;
};

class LiveBackend final : public Backend {
 public:
  LiveBackend(const ProtocolConfig& p, const LiveOptions& o)
      : protocol_(p),
        options_(o),
        participant_(o.domain_id, o.dds_xml, o.service),
        commands_(participant_, endpoints::scene_command()),
        states_(participant_, endpoints::scene_state()),
        executes_(participant_, endpoints::execute_grasp()),
        results_(participant_, endpoints::execution_result()),
        state_wait_(participant_),
        result_wait_(participant_),
        graspd_(o.domain_id, o.dds_xml, o.service) {
    state_wait_.attach(states_);
    result_wait_.attach(results_);
    const auto timeout = std::chrono::duration<double>(o.timeout_s);
    auto ready = graspd_.wait_ready(timeout);
    if (!ready) throw std::runtime_error(ready.error());
    if (ready->proposer != p.proposer) {
      throw std::runtime_error(fmt::format("graspd on {} runs the {} proposer, not {}: start it with "
                                           "inference.proposer: {} in its config (or let graspd-bench --spawn it)",
                                           participant_.where(), ready->proposer, p.proposer, p.proposer));
    }
    const auto deadline = Clock::now() + timeout;
    while (!(commands_.matched() && states_.matched() && executes_.matched() && results_.matched())) {
      if (Clock::now() > deadline) {
        throw std::runtime_error(fmt::format("no graspd-mockrobot --serve answered on {} within {:.0f} s",
                                             participant_.where(), o.timeout_s));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  Scene load_scene(int index) override {
    graspd_v1_sim_SceneCommand c{};
    c.kind = graspd_v1_sim_COMMAND_LOAD_SCENE;
    c.protocol = protocol_.protocol == "domestic" ? graspd_v1_sim_PROTOCOL_DOMESTIC : graspd_v1_sim_PROTOCOL_TABLETOP;
    c.objects = static_cast<uint32_t>(protocol_.objects);
    c.seed = protocol_.seed;
    c.scene_index = static_cast<uint32_t>(index);
    c.noise = protocol_.noise;
    c.object_set = wire::lend(protocol_.object_set);
    c.object_scaling = wire::lend(protocol_.object_scaling);
    c.arm = protocol_.executor == "arm";
    c.views = c.arm ? static_cast<uint32_t>(protocol_.views) : 0;
    state_ = command(c);
    return {state_.kind, state_.shapes};
  }

  Observation observe() override {
    graspd_v1_sim_SceneCommand c{};
    const std::string none;
    c.object_set = c.object_scaling = wire::lend(none);
    c.kind = graspd_v1_sim_COMMAND_CAPTURE;
    c.request_id = graspd_.reserve_request_id();
    state_ = command(c);
    Observation o;
    o.views = state_.views_sent;
    o.T_world_camera = state_.T_base_camera;
    o.mask = state_.mask;
    state_.depth_mm.convertTo(o.depth, CV_32F, 0.001);
    o.depth.setTo(std::numeric_limits<float>::quiet_NaN(), state_.depth_mm == 0);
    last_request_ = c.request_id;
    auto result = graspd_.wait_result(c.request_id, std::chrono::duration<double>(options_.timeout_s));
    if (!result) throw std::runtime_error(result.error());
    for (const auto& [stage, ms] : result->timings_ms) {
      if (stage == to_string(Timing::Inference)) o.proposer_ms = ms;
      if (stage == to_string(Timing::Planner)) o.planner_ms = ms;
    }
    if (!result->ok) {
      o.failure = "service error: " + result->status;
      return o;
    }
    o.grasps = result->grasps;
    o.proposals = static_cast<int>(o.grasps.size());
    plan_.reset();
    if (protocol_.executor == "arm") {
      if (!result->arm) {
        throw std::runtime_error("graspd planned no arm motion: start it with planner.arm.enabled: true (or let "
                                 "graspd-bench --spawn it)");
      }
      const auto& plans = result->arm->plans;
      o.arm_planned = static_cast<int>(plans.size());
      for (const auto& p : plans) {
        if (!p.reachable()) continue;
        ++o.arm_reachable;
        if (o.chosen < 0 && p.grasp < o.grasps.size()) {
          o.chosen = static_cast<int>(p.grasp);
          plan_ = p;
          if (p.grasp < result->choices.size()) {
            o.chosen_turned = result->choices[p.grasp].turn != 0;
            o.chosen_flipped = result->choices[p.grasp].flipped;
          }
        }
      }
      if (o.chosen < 0 && !plans.empty()) {
        o.failure = "unreachable";
        o.failure_detail = "best planned grasp: " + plans.front().status + ": " + plans.front().reason;
        return o;
      }
    } else {
      for (std::size_t i = 0; i < o.grasps.size() && o.chosen < 0; ++i) {
        if (o.grasps[i].collision_free) o.chosen = static_cast<int>(i);
      }
    }
    // Without planner.publish_colliding the service drops rejected grasps, so "no proposal"
    // then also covers proposals the planner rejected.
    if (o.chosen < 0) o.failure = o.grasps.empty() ? "no proposal" : "no plan";
    return o;
  }

  Execution execute(const GraspProposal& g) override {
    graspd_v1_sim_ExecuteGrasp e{};
    e.request_id = last_request_;
    e.pose_base = pose_to_wire(g.T_base_grasp);
    e.width = g.width;
    const formats::TrajectoryInfo none;
    const WireTrajectory to_pregrasp(plan_ ? plan_->to_pregrasp : none), approach(plan_ ? plan_->approach : none),
        lift(plan_ ? plan_->lift : none);
    e.to_pregrasp = to_pregrasp.sample();
    e.approach = approach.sample();
    e.lift = lift.sample();
    executes_.write(e);
    const auto deadline = Clock::now() + std::chrono::duration<double>(options_.timeout_s);
    std::optional<Execution> out;
    while (!out) {
      if (Clock::now() > deadline) {
        throw std::runtime_error(fmt::format("the mock robot did not report the execution of request {} within {:.0f} s",
                                             last_request_, options_.timeout_s));
      }
      result_wait_.wait(std::chrono::milliseconds(100));
      results_.take_each([&](const graspd_v1_sim_ExecutionResult& r) {
        if (r.request_id != last_request_) return;
        out = Execution{outcome_name(r.outcome), r.object_id, r.trial_time_s, r.detail ? r.detail : ""};
      });
    }
    return *out;
  }

  int visible_objects() override { return state_.visible; }

 private:
  /// Sends a command and waits for the SceneState that answers it.
  State command(graspd_v1_sim_SceneCommand c) {
    c.command_id = ++next_command_;
    commands_.write(c);
    const auto deadline = Clock::now() + std::chrono::duration<double>(options_.timeout_s);
    std::optional<State> got;
    std::string error;
    while (!got && error.empty()) {
      if (Clock::now() > deadline) {
        throw std::runtime_error(fmt::format("the mock robot did not answer command {} within {:.0f} s", c.command_id,
                                             options_.timeout_s));
      }
      state_wait_.wait(std::chrono::milliseconds(100));
      states_.take_each([&](const graspd_v1_sim_SceneState& s) {
        if (s.command_id != c.command_id) return;
        if (!s.ok) {
          error = s.message ? s.message : "failed";
          return;
        }
        State st;
        st.kind = s.kind ? s.kind : "";
        for (uint32_t i = 0; i < s.objects._length; ++i) st.shapes[s.objects._buffer[i].id] = s.objects._buffer[i].shape;
        st.visible = static_cast<int>(s.ever_visible._length);
        st.request_id = s.request_id;
        st.T_base_camera = isometry_from_row_major(s.T_base_camera);
        const int rows = static_cast<int>(s.height), cols = static_cast<int>(s.width);
        if (s.depth_mm._length == s.width * s.height && rows > 0) {
          st.depth_mm = cv::Mat1w(rows, cols, s.depth_mm._buffer).clone();
        }
        if (s.mask._length == s.width * s.height && rows > 0) st.mask = cv::Mat1w(rows, cols, s.mask._buffer).clone();
        st.views_sent = static_cast<int>(s.views_sent);
        got = std::move(st);
      });
    }
    if (!error.empty()) throw std::runtime_error("the mock robot refused command " + std::to_string(c.command_id) + ": " + error);
    return *got;
  }

  ProtocolConfig protocol_;
  LiveOptions options_;
  dds::Participant participant_;
  dds::Writer<graspd_v1_sim_SceneCommand> commands_;
  dds::Reader<graspd_v1_sim_SceneState> states_;
  dds::Writer<graspd_v1_sim_ExecuteGrasp> executes_;
  dds::Reader<graspd_v1_sim_ExecutionResult> results_;
  dds::WaitSet state_wait_, result_wait_;
  client::Client graspd_;
  uint32_t next_command_ = 0;
  uint64_t last_request_ = 0;
  std::optional<formats::ArmPlanInfo> plan_;  ///< executor "arm": of the grasp chosen last
  State state_;
};

}  // namespace

std::unique_ptr<Backend> make_live_backend(const ProtocolConfig& protocol, const LiveOptions& options) {
  if (protocol.protocol != "tabletop" && protocol.protocol != "domestic") {
    throw std::invalid_argument("unknown protocol '" + protocol.protocol + "' (tabletop or domestic)");
  }
  return std::make_unique<LiveBackend>(protocol, options);
}

ProtocolReport run_live(const ProtocolConfig& protocol, const LiveOptions& options,
                        const std::function<void(int, int, const ProtocolReport&)>& progress,
                        const std::function<void(const AttemptView&)>& on_attempt) {
  auto backend = make_live_backend(protocol, options);
  ProtocolReport report = run_protocol(*backend, protocol, progress, on_attempt);
  report.backend = "service";
  return report;
}

}  // namespace graspd::bench
