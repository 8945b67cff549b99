#include "graspd/planner/planner_node.hpp"

#include <algorithm>
#include <map>
#include <optional>

#include <octomap/OcTree.h>
#include <spdlog/spdlog.h>

#include "graspd/common/endpoints.hpp"
#include "graspd/common/geometry.hpp"
#include "graspd/common/grasp.hpp"
#include "graspd/common/grasp_wire.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/common/sight_lines.hpp"
#include "graspd/common/stages.hpp"
#include "graspd/common/topics.hpp"
#include "graspd/common/worker.hpp"
#include "graspd/planner/arm_plan_wire.hpp"
#include "graspd/planner/planner_stage.hpp"
#include "graspd/planner/scene.hpp"

namespace graspd::planner {
namespace {

using Clock = std::chrono::steady_clock;

/// Candidates copied off the wire, waiting for (or joined with) their map.
struct PendingCandidates {
  Clock::time_point arrived;
  graspd_v1_Time stamp{};
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
  std::string proposer;
  std::vector<GraspProposal> grasps;
  std::vector<std::pair<std::string, double>> timings;
};

struct PendingMap {
  Clock::time_point arrived;
  std::unique_ptr<octomap::OcTree> tree;
  std::string error;  // set when the bytes were not a map
  double build_ms = 0;  // perception's "collision_map" stage
  std::string stream_id;
  SightLines sight;     // where the frame saw through
};

}  // namespace

struct PlannerNode::Impl {
  const Config& config;
  PlannerStage stage;  // the same code graspd-bench --in-process runs
  Scene scene;         // the maps kept over frames (perception.map: kept)
  WorkerLink link;
  dds::Reader<graspd_v1_CollisionMap> maps;
  dds::Reader<graspd_v1_GraspCandidates> candidates;
  dds::Reader<graspd_v1_JointState> joint_states;
  dds::Reader<graspd_v2_MapRequest> map_requests;
  dds::Writer<graspd_v2_MapReply> map_replies;
  /// The newest joint state and when it arrived.
  std::vector<std::string> joint_names;
  std::vector<double> joint_positions;
  Clock::time_point joints_arrived{};
  dds::WaitSet waitset;
  std::map<uint64_t, PendingMap> pending_maps;
  std::map<uint64_t, PendingCandidates> pending_candidates;
  const std::string base_frame = "base";

  Impl(dds::Participant& p, const Config& c)
      : config(c),
        stage(c.gripper, c.planner),
        scene(c.perception, c.planner.scene, stage.arm()),
        link(p, Worker::Planner, c.service.heartbeat_period_s),
        maps(p, endpoints::collision_map()),
        candidates(p, endpoints::candidates()),
        joint_states(p, endpoints::worker_joint_state()),
        map_requests(p, endpoints::worker_map_request()),
        map_replies(p, endpoints::worker_map_reply()),
        waitset(p) {
    waitset.attach(maps);
    waitset.attach(candidates);
    waitset.attach(joint_states);
    waitset.attach(map_requests);
  }

  /// A client's question about the kept maps (graspd forwards it): status, clear or save.
  void answer_map_request(const graspd_v2_MapRequest& q) {
    const std::string stream = wire::to_string(q.stream_id);
    std::vector<StreamMapInfo> told;
    std::vector<uint8_t> octree;
    std::string message;
    bool ok = true;
    switch (q.action) {
      case graspd_v2_MAP_STATUS:
        told = scene.streams();
        break;
      case graspd_v2_MAP_CLEAR:
        if (stream.empty()) {
          told = scene.streams();
        } else if (auto m = scene.stream(stream)) {
          told.push_back(*m);
        }
        scene.clear(stream);
        spdlog::info("the map of {} cleared by a client", stream.empty() ? "every stream" : "stream '" + stream + "'");
        break;
      case graspd_v2_MAP_SAVE:
        if (const SceneMap* m = scene.map(stream)) {
          told.push_back(*scene.stream(stream));
          octree = m->bytes();
        } else {
          ok = false;
          message = !scene.keeps() ? "graspd keeps no map: perception.map is 'frame' (set it to 'kept')"
                                   : "no map of stream '" + stream + "': no frame of it was fused since it was started or cleared";
        }
        break;
    }
    std::vector<graspd_v2_StreamMap> wire_maps;
    for (const auto& m : told) {
      wire_maps.push_back({wire::lend(m.stream_id), static_cast<uint32_t>(m.frames), m.voxels, m.age_s,
                           config.planner.scene.resolution});
    }
    graspd_v2_MapReply r{};
    r.request_id = q.request_id;
    r.ok = ok;
    r.message = wire::lend(message);
    r.mode = wire::lend(config.perception.map);
    wire::lend(r.maps, wire_maps);
    wire::lend(r.octree, octree);
    map_replies.write(r);
  }

  void plan(uint64_t id, PendingCandidates& c, PendingMap& m) {
    const auto start = Clock::now();
    const graspd_v1_FrameHeader header{c.stamp, wire::lend(base_frame)};
    if (!m.tree) {
      link.fail(id, header, graspd_v2_STATUS_INTERNAL_ERROR, "planner: " + m.error);
      link.record(ms_since(start), false);
      return;
    }
    const std::optional<Eigen::VectorXd> from = start_posture();
    const SceneUse use = scene.update(m.stream_id, *m.tree, c.T_base_camera, c.stamp.sec + 1e-9 * c.stamp.nanosec,
                                      from ? &*from : nullptr);
    if (!use.note.empty()) spdlog::warn("request {}: {}", id, use.note);
    const SeenSpace seen{&m.sight, use.kept ? scene.map(m.stream_id) : nullptr};
    const Plan answer = stage.plan(*use.map, std::move(c.grasps), from ? &*from : nullptr, &seen);
    std::vector<graspd_v1_Grasp> ranked;
    ranked.reserve(answer.grasps.size());
    for (const auto& g : answer.grasps) ranked.push_back(to_wire(g));
    graspd_v3_GraspResult r{};
    r.header = header;
    r.request_id = id;
    r.status = graspd_v2_STATUS_OK;
    const std::string no_message;
    r.message = wire::lend(no_message);
    wire::lend(r.grasps, ranked);
    std::vector<graspd_v3_GraspChoice> choices;
    for (const auto& k : answer.choices) choices.push_back({static_cast<uint32_t>(k.tried), k.turn, k.flipped});
    wire::lend(r.choices, choices);
    std::vector<char*> notes;
    if (!use.note.empty()) notes.push_back(wire::lend(use.note));
    wire::lend(r.notes, notes);
    std::vector<std::string> names;
    names.reserve(c.timings.size() + 1);
    std::vector<graspd_v1_StageTiming> timings;
    for (const auto& [name, ms] : c.timings) {
      names.push_back(name);
      timings.push_back({nullptr, ms});
    }
    names.push_back(to_string(Timing::CollisionMap));  // built beside inference (perception_node.cpp)
    timings.push_back({nullptr, m.build_ms});
    if (use.self_filtered) {
      names.push_back(to_string(Timing::SelfFilter));  // the robot's links cut out of the frame's map
      timings.push_back({nullptr, use.self_ms});
    }
    if (use.kept) {
      names.push_back(to_string(Timing::SceneMap));  // the frame ray-cast into its stream's map
      timings.push_back({nullptr, use.fuse_ms});
    }
    const double ms = ms_since(start);
    std::optional<ArmPlanSample> plans;  // in the result's own sample (its `arm`)
    if (const kinematics::RobotDescription* robot = stage.robot()) {
      plans.emplace(id, header, robot->yaml_path, robot->chain.joint_names(), answer.arm_start, answer.arm);
      wire::lend(r.arm, &plans->sample(), 1);
      names.push_back(to_string(Timing::ArmPlanning));
      timings.push_back({nullptr, answer.arm_ms});
    }
    names.push_back(to_string(Timing::Planner));
    timings.push_back({nullptr, ms});
    for (size_t i = 0; i < timings.size(); ++i) timings[i].stage = wire::lend(names[i]);
    wire::lend(r.timings, timings);
    link.finish(r);
    link.record(ms, true);
    std::string why;
    for (const auto& [check, n] : answer.rejected) why += fmt::format(", {} {}", n, to_string(check));
    const std::string backed =
        answer.backed_off > 0 ? fmt::format(" ({} taken {} m back along the approach)", answer.backed_off,
                                            config.planner.back_off)
                              : "";
    const std::string turned = answer.turned > 0 ? fmt::format(" ({} taken turned)", answer.turned) : "";
    spdlog::debug("request {}: {} grasps clear{}{}{} ({:.1f} ms)", id, answer.clear, backed, turned, why, ms);
    if (use.self_voxels > 0) {
      spdlog::debug("request {}: {} voxels of the frame on the robot's own links, cut out ({:.1f} ms)", id,
                    use.self_voxels, use.self_ms);
    }
    if (use.kept) {
      spdlog::debug("request {}: planned in the map of stream '{}': {} frames, {} voxels ({:.1f} ms to add this one)", id,
                    m.stream_id, use.frames, use.voxels, use.fuse_ms);
    }
    if (stage.robot()) {
      spdlog::debug("request {}: the arm reaches {} of the {} planned ({:.1f} ms)", id, answer.reachable,
                    std::count_if(answer.arm.begin(), answer.arm.end(), [](const auto& a) { return a.has_value(); }),
                    answer.arm_ms);
    }
  }

  /// The newest joint state's positions of the planning group, when it names them all and is fresh
  /// (planner.arm.joint_state_max_age_s); otherwise nothing: the home posture.
  void take_joint_states() {
    joint_states.take_each([&](const graspd_v1_JointState& j) {
      joint_names.clear();
      for (uint32_t i = 0; i < j.name._length; ++i) joint_names.push_back(wire::to_string(j.name._buffer[i]));
      joint_positions = wire::to_vector<double>(j.position);
      joints_arrived = Clock::now();
    });
  }

  std::optional<Eigen::VectorXd> start_posture() {
    const kinematics::RobotDescription* robot = stage.robot();
    take_joint_states();
    if (!robot || joint_names.empty()) return std::nullopt;
    const double age = std::chrono::duration<double>(Clock::now() - joints_arrived).count();
    if (age > config.planner.arm.joint_state_max_age_s) {
      spdlog::debug("the newest joint state is {:.1f} s old: planning from the home posture", age);
      return std::nullopt;
    }
    const auto group = robot->chain.joint_names();
    Eigen::VectorXd q(static_cast<Eigen::Index>(group.size()));
    for (size_t k = 0; k < group.size(); ++k) {
      const auto it = std::find(joint_names.begin(), joint_names.end(), group[k]);
      if (it == joint_names.end() || static_cast<size_t>(it - joint_names.begin()) >= joint_positions.size()) {
        spdlog::warn("the newest joint state names no {}: planning from the home posture", group[k]);
        return std::nullopt;
      }
      q[static_cast<Eigen::Index>(k)] = joint_positions[static_cast<size_t>(it - joint_names.begin())];
    }
    return q;
  }

  void join(uint64_t id) {
    auto c = pending_candidates.find(id);
    auto m = pending_maps.find(id);
    if (c == pending_candidates.end() || m == pending_maps.end()) return;
    plan(id, c->second, m->second);
    pending_candidates.erase(c);
    pending_maps.erase(m);
  }

  void expire() {
    const auto deadline = Clock::now() - std::chrono::duration<double>(config.service.request_timeout_s);
    for (auto it = pending_maps.begin(); it != pending_maps.end();) {
      it = it->second.arrived < deadline ? pending_maps.erase(it) : std::next(it);
    }
    for (auto it = pending_candidates.begin(); it != pending_candidates.end();) {
      if (it->second.arrived < deadline) {
        const graspd_v1_FrameHeader header{it->second.stamp, wire::lend(base_frame)};
        link.fail(it->first, header, graspd_v2_STATUS_INTERNAL_ERROR, "planner: no collision map arrived for the request");
        link.record(0, false);
        it = pending_candidates.erase(it);
      } else {
        ++it;
      }
    }
  }

  void run() {
    spdlog::info("planner ready: gripper opening {} m, collision margin {} m, arm planning {}", config.gripper.max_opening,
                 config.planner.collision_margin, stage.robot() ? "on" : "off");
    link.start_heartbeats([] { return true; });
    while (!shutdown_requested()) {
      waitset.wait(std::chrono::milliseconds(50));
      take_joint_states();  // as they come: their age is counted from their arrival
      map_requests.take_each([&](const graspd_v2_MapRequest& q) { answer_map_request(q); });
      std::vector<uint64_t> ready;
      maps.take_each([&](const graspd_v1_CollisionMap& m) {
        PendingMap& entry = pending_maps[m.request_id];
        entry.arrived = Clock::now();
        entry.build_ms = m.build_ms;
        entry.stream_id = wire::to_string(m.stream_id);
        entry.tree = read_collision_map(m.octree._buffer, m.octree._length, m.resolution);
        if (!entry.tree) entry.error = "the collision map could not be read";
        entry.sight = SightLines(SightLines::from_mm(wire::to_vector<uint16_t>(m.sight_mm)), static_cast<int>(m.sight_block),
                                 PinholeCamera::from_k(static_cast<int>(m.camera.width),
                                                       static_cast<int>(m.camera.height), m.camera.k),
                                 isometry_from_row_major(m.T_base_camera));
        ready.push_back(m.request_id);
      });
      candidates.take_each([&](const graspd_v1_GraspCandidates& c) {
        link.accepted(c.request_id);
        PendingCandidates& entry = pending_candidates[c.request_id];
        entry.arrived = Clock::now();
        entry.stamp = c.header.stamp;
        entry.T_base_camera = isometry_from_row_major(c.T_base_camera);
        entry.proposer = wire::to_string(c.proposer);
        for (uint32_t i = 0; i < c.grasps._length; ++i) entry.grasps.push_back(from_wire(c.grasps._buffer[i]));
        for (uint32_t i = 0; i < c.timings._length; ++i) {
          entry.timings.emplace_back(wire::to_string(c.timings._buffer[i].stage), c.timings._buffer[i].ms);
        }
        ready.push_back(c.request_id);
      });
      for (uint64_t id : ready) {
        const auto c = pending_candidates.find(id);
        const graspd_v1_FrameHeader header{c == pending_candidates.end() ? graspd_v1_Time{} : c->second.stamp,
                                           wire::lend(base_frame)};
        if (!link.guarded(id, header, [&] { join(id); })) {
          pending_candidates.erase(id);
          pending_maps.erase(id);
        }
      }
      expire();
    }
    link.stop_heartbeats();
    spdlog::info("planner stopping (signal {})", shutdown_signal());
  }
};

PlannerNode::PlannerNode(dds::Participant& participant, const Config& config)
    : impl_(std::make_unique<Impl>(participant, config)) {}
PlannerNode::~PlannerNode() = default;
void PlannerNode::run() { impl_->run(); }

}  // namespace graspd::planner
