#include "graspd/client/client.hpp"

#include <algorithm>
#include <map>
#include <random>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <octomap/OcTree.h>

#include "graspd/common/dds.hpp"
#include "graspd/common/endpoints.hpp"
#include "graspd/common/grasp_wire.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/common/topics.hpp"
#include "graspd/common/worker.hpp"
#include "graspd/config/config.hpp"
#include "graspd/formats/files.hpp"

namespace graspd::client {

using formats::ArmPlanInfo;
using formats::ArmPlans;
using formats::DeliveryInfo;
using formats::DepthRequest;
using formats::MapAction;
using formats::MapAnswer;
using formats::Result;
using formats::Ros2Info;
using formats::StatusInfo;
using formats::StreamMap;
using formats::TrajectoryInfo;
using formats::WorkerInfo;

namespace {

using Clock = std::chrono::steady_clock;

ArmPlans to_arm_plans(const graspd_v1_ArmPlanResult& a);

Result to_result(const graspd_v3_GraspResult& r) {
  Result out;
  out.request_id = r.request_id;
  out.ok = r.status == graspd_v2_STATUS_OK;
  out.status = wire::result_status_name(r.status);
  out.message = wire::to_string(r.message);
  for (uint32_t i = 0; i < r.grasps._length; ++i) out.grasps.push_back(from_wire(r.grasps._buffer[i]));
  for (uint32_t i = 0; i < r.timings._length; ++i) {
    out.timings_ms.emplace_back(wire::to_string(r.timings._buffer[i].stage), r.timings._buffer[i].ms);
  }
  if (r.arm._length > 0) out.arm = to_arm_plans(r.arm._buffer[0]);
  for (uint32_t i = 0; i < r.choices._length; ++i) {
    const auto& c = r.choices._buffer[i];
    out.choices.push_back({c.tried, c.turn, c.flipped});
  }
  for (uint32_t i = 0; i < r.notes._length; ++i) out.notes.push_back(wire::to_string(r.notes._buffer[i]));
  return out;
}

StatusInfo to_status(const graspd_v1_ServiceStatus& s) {
  StatusInfo out;
  out.version = wire::to_string(s.version);
  out.uptime_s = s.uptime_s;
  out.ready = s.ready;
  for (uint32_t i = 0; i < s.workers._length; ++i) {
    const auto& w = s.workers._buffer[i];
    WorkerInfo info;
    info.name = wire::to_string(w.name);
    info.state = wire::worker_state_name(w.state);
    info.pid = w.pid;
    info.restarts = w.restarts;
    info.frames_served = w.frames_served;
    info.errors = w.errors;
    info.latency_p50_ms = w.latency_p50_ms;
    info.latency_p99_ms = w.latency_p99_ms;
    out.workers.push_back(info);  // where it runs: add_places
  }
  out.requests_received = s.requests_received;
  out.results_ok = s.results_ok;
  out.results_error = s.results_error;
  out.in_flight = s.in_flight;
  out.latency_p50_ms = s.latency_p50_ms;
  out.latency_p99_ms = s.latency_p99_ms;
  out.proposer = wire::to_string(s.proposer);
  out.model = wire::to_string(s.model);
  return out;
}

Ros2Info to_ros2(const graspd_v1_Ros2Status& s) {
  Ros2Info o;
  o.image_topic = wire::to_string(s.image_topic);
  o.camera_info_topic = wire::to_string(s.camera_info_topic);
  o.poses_topic = wire::to_string(s.poses_topic);
  o.grasps_topic = wire::to_string(s.grasps_topic);
  o.base_frame = wire::to_string(s.base_frame);
  o.transform_source = wire::to_string(s.transform_source);
  o.image_writers = s.image_writers;
  o.images_received = s.images_received;
  o.camera_infos_received = s.camera_infos_received;
  o.transforms_received = s.transforms_received;
  o.images_served = s.images_served;
  o.results_published = s.results_published;
  o.skipped_busy = s.skipped_busy;
  o.no_camera_info = s.no_camera_info;
  o.no_transform = s.no_transform;
  o.unsupported_encoding = s.unsupported_encoding;
  o.size_mismatch = s.size_mismatch;
  o.invalid_camera_info = s.invalid_camera_info;
  o.last_error = wire::to_string(s.last_error);
  return o;
}

DeliveryInfo to_delivery(const graspd_v1_DeliveryStatus& s) {
  return {s.write_errors, s.results_undelivered, wire::to_string(s.last_error)};
}

/// Where the workers run (graspd/v1/workers), as read.
struct Places {
  std::string daemon_host;
  int daemon_pid = 0;
  std::vector<WorkerInfo> workers;  // name and the place fields only
};

Places to_places(const graspd_v1_WorkerPlaces& p) {
  Places out{wire::to_string(p.daemon_host), p.daemon_pid, {}};
  for (uint32_t i = 0; i < p.workers._length; ++i) {
    const auto& w = p.workers._buffer[i];
    WorkerInfo info;
    info.name = wire::to_string(w.name);
    info.origin = w.origin == graspd_v1_WORKER_REMOTE ? "remote" : "local";
    info.host = wire::to_string(w.host);
    info.in_flight = w.in_flight;
    info.lost = w.lost;
    info.heartbeat_age_s = w.heartbeat_age_s;
    out.workers.push_back(info);
  }
  return out;
}

/// Adds where each worker runs to the status. The daemon lists the workers in the same order in
/// both (a pool's inference workers share a name); a status and places of different moments (a
/// worker joined in between) are not paired.
void add_places(StatusInfo& s, const Places& p) {
  if (p.workers.size() != s.workers.size()) return;
  for (size_t i = 0; i < s.workers.size(); ++i) {
    if (p.workers[i].name != s.workers[i].name) return;
  }
  s.daemon_host = p.daemon_host;
  s.daemon_pid = p.daemon_pid;
  for (size_t i = 0; i < s.workers.size(); ++i) {
    auto& w = s.workers[i];
    const auto& place = p.workers[i];
    w.origin = place.origin;
    w.host = place.host;
    w.in_flight = place.in_flight;
    w.lost = place.lost;
    w.heartbeat_age_s = place.heartbeat_age_s;
  }
}

std::string builtin_xml() { return Config{}.dds_xml(); }

const char* arm_status_name(graspd_v1_ArmPlanStatus s) {
  switch (s) {
    case graspd_v1_ARM_PLANNED: return "planned";
    case graspd_v1_ARM_START_INVALID: return "start_invalid";
    case graspd_v1_ARM_OUT_OF_REACH: return "out_of_reach";
    case graspd_v1_ARM_NO_IK: return "no_ik";
    case graspd_v1_ARM_GRASP_COLLIDES: return "grasp_collides";
    case graspd_v1_ARM_APPROACH_BLOCKED: return "approach_blocked";
    case graspd_v1_ARM_LIFT_BLOCKED: return "lift_blocked";
    case graspd_v1_ARM_NO_PATH: return "no_path";
  }
  return "unknown";
}

std::vector<std::string> to_strings(const dds_sequence_string& seq) {
  std::vector<std::string> out;
  for (uint32_t i = 0; i < seq._length; ++i) out.push_back(wire::to_string(seq._buffer[i]));
  return out;
}

TrajectoryInfo to_trajectory(const graspd_v1_JointTrajectory& t) {
  TrajectoryInfo out;
  out.joint_names = to_strings(t.joint_names);
  for (uint32_t i = 0; i < t.points._length; ++i) {
    const auto& p = t.points._buffer[i];
    out.points.push_back({p.time_from_start, wire::to_vector<double>(p.positions), wire::to_vector<double>(p.velocities)});
  }
  return out;
}

ArmPlans to_arm_plans(const graspd_v1_ArmPlanResult& a) {
  ArmPlans out;
  out.robot = wire::to_string(a.robot);
  out.joint_names = to_strings(a.joint_names);
  out.start = wire::to_vector<double>(a.start);
  for (uint32_t i = 0; i < a.plans._length; ++i) {
    const auto& p = a.plans._buffer[i];
    out.plans.push_back({p.grasp_index, arm_status_name(p.status), wire::to_string(p.reason), p.planning_ms,
                         to_trajectory(p.to_pregrasp), to_trajectory(p.approach), to_trajectory(p.lift)});
  }
  return out;
}

}  // namespace

struct Client::Impl {
  dds::Participant participant;
  dds::Writer<graspd_v1_DepthFrame> frames;
  dds::Writer<graspd_v1_JointState> joint_states;
  dds::Reader<graspd_v3_GraspResult> results;  // v3: "skipped", the arm plans and the grasps' choices inside
  dds::Reader<graspd_v1_ServiceStatus> statuses;
  dds::Reader<graspd_v1_Ros2Status> ros2_statuses;
  dds::Reader<graspd_v1_DeliveryStatus> delivery_statuses;
  dds::Reader<graspd_v1_WorkerPlaces> worker_places;
  dds::WaitSet waitset;
  std::optional<StatusInfo> last_status;
  std::optional<Ros2Info> last_ros2;
  std::optional<DeliveryInfo> last_delivery;
  std::optional<Places> last_places;
  std::map<uint64_t, Result> unclaimed;  // results that arrived while waiting for another
  uint64_t id_prefix;
  uint32_t next_id = 1;
  /// The map topics, made with the first map request (most clients never ask).
  struct MapEndpoints {
    dds::Writer<graspd_v2_MapRequest> requests;
    dds::Reader<graspd_v2_MapReply> replies;
    explicit MapEndpoints(const dds::Participant& p)
        : requests(p, endpoints::map_request()), replies(p, endpoints::map_reply()) {}
  };
  std::unique_ptr<MapEndpoints> map_endpoints;

  Impl(uint32_t domain, const std::string& xml, const std::string& service)
      : participant(domain, xml.empty() ? builtin_xml() : xml, service),
        frames(participant, endpoints::depth_frame()),
        joint_states(participant, endpoints::joint_state_writer()),
        results(participant, endpoints::grasp_result_v3()),
        statuses(participant, endpoints::service_status()),
        ros2_statuses(participant, endpoints::ros2_status()),
        delivery_statuses(participant, endpoints::delivery_status()),
        worker_places(participant, endpoints::worker_places()),
        waitset(participant) {
    waitset.attach(results);
    waitset.attach(statuses);
    std::random_device rd;
    id_prefix = (static_cast<uint64_t>(rd()) & 0x7fffffffu) << 32;
  }

  void pump(std::chrono::milliseconds wait) {
    waitset.wait(wait);
    ros2_statuses.take_each([&](const graspd_v1_Ros2Status& s) { last_ros2 = to_ros2(s); });
    delivery_statuses.take_each([&](const graspd_v1_DeliveryStatus& s) { last_delivery = to_delivery(s); });
    worker_places.take_each([&](const graspd_v1_WorkerPlaces& p) { last_places = to_places(p); });
    statuses.take_each([&](const graspd_v1_ServiceStatus& s) { last_status = to_status(s); });
  }
};

Client::Client(uint32_t domain_id, const std::string& config_xml, const std::string& service)
    : impl_(std::make_unique<Impl>(domain_id, config_xml, service)) {}
Client::~Client() = default;

tl::expected<StatusInfo, std::string> Client::status(std::chrono::duration<double> timeout, bool fresh) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  if (fresh) {
    impl_->pump(std::chrono::milliseconds(0));
    impl_->last_status.reset();
    impl_->last_ros2.reset();
    impl_->last_delivery.reset();
    impl_->last_places.reset();
  }
  while (!impl_->last_status && Clock::now() < deadline) impl_->pump(std::chrono::milliseconds(20));
  // Take what else is queued so the newest status wins.
  impl_->pump(std::chrono::milliseconds(0));
  if (!impl_->last_status) {
    const auto& p = impl_->participant;
    return tl::unexpected(fmt::format("no graspd answered on {} within {} s (is graspd running with {}?)", p.where(),
                                      timeout.count(), fmt::join(place_args(p.domain_id(), p.service()), " ")));
  }
  // A daemon with its ROS 2 front end publishes a Ros2Status beside the ServiceStatus: once its
  // writer is matched, wait (within the timeout) for the sample, which follows the match.
  // The same for the DeliveryStatus and the workers' places, which every daemon publishes right
  // after its status.
  const auto missing = [&] {
    return (!impl_->last_ros2 && impl_->ros2_statuses.matched() > 0) ||
           (!impl_->last_delivery && impl_->delivery_statuses.matched() > 0) ||
           (!impl_->last_places && impl_->worker_places.matched() > 0);
  };
  while (missing() && Clock::now() < deadline) impl_->pump(std::chrono::milliseconds(20));
  StatusInfo s = *impl_->last_status;
  s.ros2 = impl_->last_ros2;
  s.delivery = impl_->last_delivery;
  if (impl_->last_places) add_places(s, *impl_->last_places);
  return s;
}

tl::expected<StatusInfo, std::string> Client::wait_ready(std::chrono::duration<double> timeout) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  while (Clock::now() < deadline) {
    impl_->pump(std::chrono::milliseconds(20));
    if (impl_->last_status && impl_->last_status->ready && impl_->frames.matched() > 0 &&
        impl_->results.matched() > 0) {
      return *impl_->last_status;
    }
  }
  if (!impl_->last_status) return status(std::chrono::seconds(0));  // the "no graspd answered" error
  std::string why = "graspd on " + impl_->participant.where() + " is not ready:";
  for (const auto& w : impl_->last_status->workers) why += " " + w.name + "=" + w.state;
  return tl::unexpected(why);
}

uint64_t Client::reserve_request_id() { return impl_->id_prefix | impl_->next_id++; }

uint64_t Client::send(const DepthRequest& req) { return send(req, reserve_request_id()); }

uint64_t Client::send(const DepthRequest& req, uint64_t id) {
  const cv::Mat depth = req.depth.isContinuous() ? req.depth : req.depth.clone();
  graspd_v1_DepthFrame f{};
  f.header.stamp = now_stamp();
  f.header.frame_id = wire::lend(req.frame_id);
  f.request_id = id;
  f.stream_id = wire::lend(req.stream_id);
  f.camera.width = static_cast<uint32_t>(req.camera.width);
  f.camera.height = static_cast<uint32_t>(req.camera.height);
  std::copy(req.camera.k.begin(), req.camera.k.end(), f.camera.k);
  f.camera.distortion_model = wire::lend(req.camera.distortion_model);
  wire::lend(f.camera.d, req.camera.d);
  isometry_to_row_major(req.camera.T_base_camera, f.T_base_camera);
  f.width = static_cast<uint32_t>(depth.cols);
  f.height = static_cast<uint32_t>(depth.rows);
  const std::string encoding = depth.type() == CV_32FC1 ? "32FC1" : depth.type() == CV_16UC1 ? "16UC1" : "unsupported";
  f.encoding = wire::lend(encoding);
  f.is_bigendian = 0;
  f.step = static_cast<uint32_t>(depth.cols * depth.elemSize());
  wire::lend(f.data, depth.data, depth.total() * depth.elemSize());
  const cv::Mat1b mask = req.target_mask.empty() || req.target_mask.isContinuous() ? req.target_mask
                                                                                   : cv::Mat1b(req.target_mask.clone());
  if (req.target_box) {
    f.target.kind = graspd_v1_TARGET_BOX;
    f.target.box = {static_cast<uint32_t>(req.target_box->x), static_cast<uint32_t>(req.target_box->y),
                    static_cast<uint32_t>(req.target_box->width), static_cast<uint32_t>(req.target_box->height)};
  } else if (!req.target_mask.empty()) {
    f.target.kind = graspd_v1_TARGET_MASK;
    wire::lend(f.target.mask, mask.data, mask.total());
  }
  impl_->frames.write(f);
  return id;
}

void Client::send_joint_state(const std::vector<std::string>& names, const std::vector<double>& positions) {
  if (names.size() != positions.size()) {
    throw std::invalid_argument("a joint state needs one position per name (" + std::to_string(names.size()) +
                                " names, " + std::to_string(positions.size()) + " positions)");
  }
  std::vector<char*> name_pointers;
  for (const auto& n : names) name_pointers.push_back(wire::lend(n));
  graspd_v1_JointState j{};
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now).count();
  const std::string frame = "base";
  j.header = {{static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000)}, wire::lend(frame)};
  wire::lend(j.name, name_pointers);
  wire::lend(j.position, positions);
  impl_->joint_states.write(j);
}

tl::expected<Result, std::string> Client::wait_result(uint64_t request_id, std::chrono::duration<double> timeout) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  while (true) {
    if (auto it = impl_->unclaimed.find(request_id); it != impl_->unclaimed.end()) {
      Result r = std::move(it->second);
      impl_->unclaimed.erase(it);
      return r;
    }
    impl_->results.take_each([&](const graspd_v3_GraspResult& r) {
      if ((r.request_id & 0xffffffff00000000ull) == impl_->id_prefix) impl_->unclaimed[r.request_id] = to_result(r);
    });
    if (impl_->unclaimed.count(request_id)) continue;
    if (Clock::now() >= deadline) break;
    impl_->pump(std::chrono::milliseconds(20));
  }
  return tl::unexpected("no result for request " + std::to_string(request_id) + " within " +
                        std::to_string(timeout.count()) + " s");
}

tl::expected<Result, std::string> Client::request(const DepthRequest& req, std::chrono::duration<double> timeout) {
  auto r = request_or_why(req, timeout);
  if (!r) return tl::unexpected(r.error().message);
  return std::move(*r);
}

tl::expected<Result, Client::NoAnswer> Client::request_or_why(const DepthRequest& req,
                                                               std::chrono::duration<double> timeout) {
  const auto start = Clock::now();
  auto ready = wait_ready(timeout);
  if (!ready) return tl::unexpected(NoAnswer{"unavailable", ready.error()});
  uint64_t id = 0;
  try {
    id = send(req);
  } catch (const std::runtime_error& e) {
    return tl::unexpected(NoAnswer{"unavailable", std::string("the frame was not sent: ") + e.what()});
  }
  const auto left = timeout - std::chrono::duration<double>(Clock::now() - start);
  auto r = wait_result(id, std::max(left, std::chrono::duration<double>(0.1)));
  if (!r) return tl::unexpected(NoAnswer{"timeout", r.error(), id});
  return std::move(*r);
}

tl::expected<MapAnswer, std::string> Client::map(MapAction action, const std::string& stream_id,
                                                 std::chrono::duration<double> timeout) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  auto ready = wait_ready(timeout);
  if (!ready) return tl::unexpected(ready.error());
  if (!impl_->map_endpoints) impl_->map_endpoints = std::make_unique<Impl::MapEndpoints>(impl_->participant);
  auto& m = *impl_->map_endpoints;
  while ((m.requests.matched() == 0 || m.replies.matched() == 0) && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (m.requests.matched() == 0 || m.replies.matched() == 0) {
    return tl::unexpected(fmt::format("graspd on {} does not serve {} (a graspd older than this client?)",
                                      impl_->participant.where(), topics::kMapRequest));
  }
  graspd_v2_MapRequest q{};
  q.request_id = reserve_request_id();
  q.action = action == MapAction::Status ? graspd_v2_MAP_STATUS
             : action == MapAction::Clear ? graspd_v2_MAP_CLEAR
                                          : graspd_v2_MAP_SAVE;
  q.stream_id = wire::lend(stream_id);
  m.requests.write(q);
  std::optional<tl::expected<MapAnswer, std::string>> answer;
  while (!answer && Clock::now() < deadline) {
    m.replies.take_each([&](const graspd_v2_MapReply& r) {
      if (r.request_id != q.request_id) return;
      if (!r.ok) {
        answer = tl::unexpected(wire::to_string(r.message));
        return;
      }
      MapAnswer a;
      a.mode = wire::to_string(r.mode);
      for (uint32_t i = 0; i < r.maps._length; ++i) {
        const auto& s = r.maps._buffer[i];
        a.maps.push_back({wire::to_string(s.stream_id), s.frames, s.voxels, s.age_s, s.resolution});
      }
      a.octree = wire::to_vector<uint8_t>(r.octree);
      answer = std::move(a);
    });
    if (!answer) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!answer) return tl::unexpected(fmt::format("no answer to the map request within {} s", timeout.count()));
  return std::move(*answer);
}

void Client::watch(const std::function<bool(const Result&)>& fn, const std::function<bool()>& stop) {
  bool go_on = true;
  while (go_on && !stop()) {
    impl_->pump(std::chrono::milliseconds(50));
    impl_->results.take_each([&](const graspd_v3_GraspResult& r) {
      if (go_on) go_on = fn(to_result(r));
    });
  }
}

tl::expected<std::unique_ptr<octomap::OcTree>, std::string> Client::saved_map(const std::string& stream_id,
                                                                              std::chrono::duration<double> timeout) {
  auto saved = map(MapAction::Save, stream_id, timeout);
  if (!saved) return tl::unexpected(saved.error());
  return formats::read_octree(saved->octree);
}

}  // namespace graspd::client
