#include "mock_world.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "graspd/client/client.hpp"
#include "graspd/common/dds.hpp"
#include "graspd/common/endpoints.hpp"
#include "graspd/common/geometry.hpp"
#include "graspd/common/grasp.hpp"
#include "graspd/common/grasp_wire.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/common/wire.hpp"
#include "graspd/formats/files.hpp"
#include "graspd/sim/arm_executor.hpp"
#include "graspd/sim/episode.hpp"
#include "graspd/sim/head_views.hpp"

namespace graspd::mockrobot {

using sim::ArmExecutor;
using sim::ArmMotion;
using sim::Episode;
using sim::EpisodeConfig;
using sim::FreeFlyingGripper;
using sim::HeadStream;
using sim::ObjectCatalog;
using sim::Protocol;
using sim::RobotHead;
using sim::RobotStance;
using sim::TrialOutcome;
using sim::TrialResult;
using sim::arm_executor;
using sim::kHeadStream;
using sim::load_object_set;
using sim::parse_object_scaling;
using sim::thesis_camera;

namespace {

graspd_v1_sim_ExecutionOutcome to_wire(TrialOutcome o) {
  switch (o) {
    case TrialOutcome::Success: return graspd_v1_sim_OUTCOME_SUCCESS;
    case TrialOutcome::ApproachCollides: return graspd_v1_sim_OUTCOME_APPROACH_COLLIDES;
    case TrialOutcome::FailedToGrasp: return graspd_v1_sim_OUTCOME_FAILED_TO_GRASP;
    case TrialOutcome::GraspedFurniture: return graspd_v1_sim_OUTCOME_GRASPED_FURNITURE;
    case TrialOutcome::RetreatCollides: return graspd_v1_sim_OUTCOME_RETREAT_COLLIDES;
    case TrialOutcome::Overrun: return graspd_v1_sim_OUTCOME_TRIAL_OVERRUN;
    case TrialOutcome::Unreachable: return graspd_v1_sim_OUTCOME_UNREACHABLE;
    case TrialOutcome::ArmCollides: return graspd_v1_sim_OUTCOME_ARM_COLLIDES;
  }
  return graspd_v1_sim_OUTCOME_ERROR;
}

kinematics::JointTrajectory trajectory_from_wire(const graspd_v1_JointTrajectory& t) {
  kinematics::JointTrajectory out;
  for (uint32_t i = 0; i < t.joint_names._length; ++i) {
    out.joint_names.emplace_back(t.joint_names._buffer[i] ? t.joint_names._buffer[i] : "");
  }
  for (uint32_t i = 0; i < t.points._length; ++i) {
    const auto& p = t.points._buffer[i];
    kinematics::TrajectoryPoint point;
    point.time = p.time_from_start;
    point.position = Eigen::Map<const Eigen::VectorXd>(p.positions._buffer, p.positions._length);
    point.velocity = Eigen::Map<const Eigen::VectorXd>(p.velocities._buffer, p.velocities._length);
    out.points.push_back(std::move(point));
  }
  return out;
}

/// The reply to a command, in C++ memory until it is written.
struct StateReply {
  uint32_t command_id = 0;
  bool ok = true;
  std::string message;
  uint64_t request_id = 0;
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
  cv::Mat1w depth_mm, mask;
  int views_sent = 0;
};

class World {
 public:
  World(uint32_t domain, const std::string& service, const Config& config, double timeout_s)
      : config_(config),
        timeout_(timeout_s),
        participant_(domain, config.dds_xml(), service),
        commands_(participant_, endpoints::scene_command()),
        states_(participant_, endpoints::scene_state()),
        executes_(participant_, endpoints::execute_grasp()),
        results_(participant_, endpoints::execution_result()),
        waitset_(participant_),
        graspd_(domain, config.dds_xml(), service) {
    waitset_.attach(commands_);
    waitset_.attach(executes_);
  }

  void wait_for_graspd(double timeout_s) {
    auto ready = graspd_.wait_ready(std::chrono::duration<double>(timeout_s));
    if (!ready) throw std::runtime_error(ready.error());
  }

  void serve() {
    spdlog::info("serving the simulated world on {} (topics graspd/v1/sim/*)", participant_.where());
    while (!shutdown_requested()) {
      waitset_.wait(std::chrono::milliseconds(200));
      commands_.take_each([&](const graspd_v1_sim_SceneCommand& c) { on_command(c); });
      executes_.take_each([&](const graspd_v1_sim_ExecuteGrasp& e) { on_execute(e); });
    }
  }

 private:
  void on_command(const graspd_v1_sim_SceneCommand& c) {
    StateReply reply;
    reply.command_id = c.command_id;
    try {
      if (c.kind == graspd_v1_sim_COMMAND_LOAD_SCENE) {
        load(c);
      } else if (c.kind == graspd_v1_sim_COMMAND_CAPTURE) {
        capture(c.request_id, reply);
      } else {
        throw std::invalid_argument(fmt::format("unknown command kind {}", static_cast<int>(c.kind)));
      }
    } catch (const std::exception& e) {
      reply.ok = false;
      reply.message = e.what();
      spdlog::warn("command {}: {}", c.command_id, reply.message);
    }
    write_state(reply);
  }

  void load(const graspd_v1_sim_SceneCommand& c) {
    EpisodeConfig ec;
    ec.protocol = c.protocol == graspd_v1_sim_PROTOCOL_DOMESTIC ? Protocol::Domestic : Protocol::Tabletop;
    if (c.objects < 1 || c.objects > 100) throw std::invalid_argument(fmt::format("objects {} not in [1, 100]", c.objects));
    ec.objects = static_cast<int>(c.objects);
    ec.noise = c.noise;
    const std::string object_set = c.object_set ? c.object_set : "";
    const std::string scaling = c.object_scaling && *c.object_scaling ? c.object_scaling : "none";
    if (object_set != catalog_dir_ || scaling != catalog_scaling_) {  // load a folder once, not per scene
      catalog_ = load_object_set(object_set, parse_object_scaling(scaling));
      catalog_dir_ = object_set;
      catalog_scaling_ = scaling;
    }
    ec.catalog = catalog_;
    if (c.arm && !arm_) arm_ = arm_executor(config_);  // a bad robot description: the command fails
    with_arm_ = c.arm;
    // A new scene: the robot stood nowhere yet.
    if (c.arm) head_.emplace(*arm_, static_cast<int>(std::min<uint32_t>(c.views, 12)));
    episode_ = std::make_unique<Episode>(ec, c.seed, static_cast<int>(c.scene_index));
    spdlog::info("scene {} of seed {} ({}, {}): {} objects", c.scene_index, c.seed, to_string(ec.protocol),
                 episode_->kind(), episode_->initial_objects());
  }

  void capture(uint64_t request_id, StateReply& reply) {
    if (!episode_) throw std::logic_error("no scene loaded: send COMMAND_LOAD_SCENE first");
    // The free gripper's world is graspd's base frame; the arm's robot stands where it looks from.
    T_world_base_ = Eigen::Isometry3d::Identity();
    Episode::Frame frame;
    if (with_arm_) {
      // Where it comes to stand anew the head looks around first; graspd answers its views to this
      // world's own client, the attempt's frame to the benchmark.
      RobotHead::Attempt a = head_->next(*episode_, episode_->next_view(),
                                         head_stream(graspd_, std::chrono::duration<double>(timeout_)));
      T_world_base_ = a.stance.T_world_base;
      reply.views_sent = a.views_sent;
      frame = std::move(a.frame);
    } else {
      frame = episode_->next_frame();
    }
    const formats::DepthRequest req = frame_request(frame, T_world_base_, with_arm_ && head_->views() > 0);
    graspd_.send(req, request_id);
    reply.request_id = request_id;
    reply.T_base_camera = req.camera.T_base_camera;
    reply.depth_mm = req.depth;
    reply.mask = frame.image.mask;
    spdlog::debug("frame {} sent to graspd", request_id);
  }

  void write_state(const StateReply& r) {
    graspd_v1_sim_SceneState s{};
    s.command_id = r.command_id;
    s.ok = r.ok;
    s.message = wire::lend(r.message);
    const std::string kind = episode_ ? episode_->kind() : "";
    s.kind = wire::lend(kind);
    std::vector<graspd_v1_sim_ObjectInfo> objects;
    std::vector<uint16_t> visible;
    if (episode_) {
      for (const auto& o : episode_->objects()) objects.push_back({o.id, wire::lend(o.shape)});
      for (const int id : episode_->ever_visible()) visible.push_back(static_cast<uint16_t>(id));
    }
    wire::lend(s.objects, objects);
    wire::lend(s.ever_visible, visible);
    s.request_id = r.request_id;
    isometry_to_row_major(r.T_base_camera, s.T_base_camera);
    s.width = static_cast<uint32_t>(r.mask.cols);
    s.height = static_cast<uint32_t>(r.mask.rows);
    const cv::Mat1w depth = r.depth_mm.isContinuous() ? r.depth_mm : cv::Mat1w(r.depth_mm.clone());
    const cv::Mat1w mask = r.mask.isContinuous() ? r.mask : cv::Mat1w(r.mask.clone());
    wire::lend(s.depth_mm, depth.ptr<uint16_t>(), depth.total());
    wire::lend(s.mask, mask.ptr<uint16_t>(), mask.total());
    s.views_sent = static_cast<uint32_t>(r.views_sent);
    states_.write(s);
  }

  void on_execute(const graspd_v1_sim_ExecuteGrasp& e) {
    graspd_v1_sim_ExecutionResult out{};
    out.request_id = e.request_id;
    out.object_id = -1;
    std::string detail;
    try {
      if (!episode_) throw std::logic_error("no scene loaded: send COMMAND_LOAD_SCENE first");
      if (!std::isfinite(e.width)) throw std::invalid_argument("width is not finite");
      const Eigen::Isometry3d T_world_grasp = T_world_base_ * pose_from_wire(e.pose_base);
      TrialResult r;
      if (with_arm_) {
        const ArmMotion motion{T_world_base_, trajectory_from_wire(e.to_pregrasp), trajectory_from_wire(e.approach),
                               trajectory_from_wire(e.lift)};
        const bool planned = !motion.approach.points.empty();
        r = episode_->execute(*arm_, {T_world_grasp, e.width, planned ? &motion : nullptr});
      } else {
        r = episode_->execute(gripper_, {T_world_grasp, e.width});
      }
      out.outcome = to_wire(r.outcome);
      out.object_id = r.object_id;
      out.trial_time_s = r.wall_time_s;
      detail = r.detail;
      spdlog::info("grasp of request {}: {} ({}), {} objects left", e.request_id, to_string(r.outcome), r.detail,
                   episode_->objects().size());
    } catch (const std::exception& ex) {
      out.outcome = graspd_v1_sim_OUTCOME_ERROR;
      detail = ex.what();
      spdlog::warn("grasp of request {}: {}", e.request_id, detail);
    }
    out.detail = wire::lend(detail);
    out.objects_left = episode_ ? static_cast<uint32_t>(episode_->objects().size()) : 0;
    results_.write(out);
  }

  Config config_;
  double timeout_;  ///< s, for graspd's answers to the head's views and map requests
  FreeFlyingGripper gripper_{config_.gripper};
  std::optional<ArmExecutor> arm_;  ///< built by the first scene an arm executes
  std::optional<RobotHead> head_;   ///< the arm's head, per scene
  bool with_arm_ = false;
  Eigen::Isometry3d T_world_base_ = Eigen::Isometry3d::Identity();  ///< where the robot stood for the last frame
  dds::Participant participant_;
  dds::Reader<graspd_v1_sim_SceneCommand> commands_;
  dds::Writer<graspd_v1_sim_SceneState> states_;
  dds::Reader<graspd_v1_sim_ExecuteGrasp> executes_;
  dds::Writer<graspd_v1_sim_ExecutionResult> results_;
  dds::WaitSet waitset_;
  client::Client graspd_;
  std::unique_ptr<Episode> episode_;
  std::shared_ptr<const ObjectCatalog> catalog_;
  std::string catalog_dir_, catalog_scaling_ = "none";
};

}  // namespace

formats::DepthRequest frame_request(const Episode::Frame& frame, const Eigen::Isometry3d& T_world_base,
                                   bool on_head_stream) {
  formats::DepthRequest r;
  r.depth = formats::depth_to_millimetres(frame.image.depth);
  r.camera = formats::camera_info(thesis_camera(), T_world_base.inverse() * frame.T_world_camera);
  if (on_head_stream) r.stream_id = kHeadStream;
  return r;
}

HeadStream head_stream(client::Client& graspd, std::chrono::duration<double> timeout) {
  return {[&graspd, timeout] {
            auto cleared = graspd.map(formats::MapAction::Clear, kHeadStream, timeout);
            if (!cleared) spdlog::warn("the map of stream '{}' was not cleared: {}", kHeadStream, cleared.error());
          },
          [&graspd, timeout](const Episode::Frame& view, const RobotStance& stance) {
            auto answer = graspd.request(frame_request(view, stance.T_world_base, true), timeout);
            if (!answer) throw std::runtime_error("a view of the head: " + answer.error());
            if (!answer->ok) spdlog::warn("graspd refused a view of the head: {}", answer->message);
            return answer->ok;
          }};
}

int serve_world(uint32_t domain_id, const std::string& service, const Config& config, double timeout_s) {
  World world(domain_id, service, config, timeout_s);
  world.wait_for_graspd(timeout_s);
  world.serve();
  spdlog::info("stopped");
  return 0;
}

}  // namespace graspd::mockrobot
