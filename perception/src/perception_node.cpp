#include "graspd/perception/perception_node.hpp"

#include <map>
#include <memory>
#include <thread>

#include <spdlog/spdlog.h>

#include "graspd/common/endpoints.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/common/stages.hpp"
#include "graspd/common/topics.hpp"
#include "graspd/common/worker.hpp"
#include "graspd/perception/collision_map.hpp"
#include "graspd/perception/frame_view.hpp"
#include "graspd/perception/perception_stage.hpp"

#include <octomap/OcTree.h>

namespace graspd::perception {

DepthFrameView view_of(const graspd_v1_DepthFrame& f) {
  DepthFrameView v;
  v.camera_width = f.camera.width;
  v.camera_height = f.camera.height;
  v.width = f.width;
  v.height = f.height;
  std::copy(std::begin(f.camera.k), std::end(f.camera.k), v.k.begin());
  v.d = wire::to_vector<double>(f.camera.d);
  v.distortion_model = wire::to_string(f.camera.distortion_model);
  std::copy(std::begin(f.T_base_camera), std::end(f.T_base_camera), v.T_base_camera.begin());
  v.encoding = wire::to_string(f.encoding);
  v.is_bigendian = f.is_bigendian != 0;
  v.step = f.step;
  v.data = f.data._buffer;
  v.data_size = f.data._length;
  v.target_kind = static_cast<int>(f.target.kind);
  v.target_box = {f.target.box.x, f.target.box.y, f.target.box.width, f.target.box.height};
  v.target_mask = f.target.mask._buffer;
  v.target_mask_size = f.target.mask._length;
  return v;
}

namespace {

using Clock = std::chrono::steady_clock;

/// The prepared frames for one inference worker: a writer on that worker's own topic.
struct InferenceOutlet {
  dds::Writer<graspd_v1_PreparedFrame> writer;
  Clock::time_point last_used;
  InferenceOutlet(dds::Participant& p, uint64_t instance) : writer(p, endpoints::prepared_frame(instance)) {}
};

/// An outlet nobody was sent to for this long is closed (its worker is gone or idle).
constexpr auto kOutletIdle = std::chrono::seconds(60);

}  // namespace

struct PerceptionNode::Impl {
  const Config& config;
  dds::Participant& participant;
  WorkerLink link;
  dds::Reader<graspd_v1_WorkerFrame> frames;
  dds::Writer<graspd_v1_CollisionMap> maps;
  std::map<uint64_t, std::unique_ptr<InferenceOutlet>> outlets;  // by inference worker instance
  dds::WaitSet waitset;
  PerceptionStage stage;  // the same code graspd-bench --in-process runs

  Impl(dds::Participant& p, const Config& c)
      : config(c),
        participant(p),
        link(p, Worker::Perception, c.service.heartbeat_period_s),
        frames(p, endpoints::worker_frame()),
        maps(p, endpoints::collision_map()),
        waitset(p),
        stage(c.perception, c.planner.reads_unseen_space()) {
    waitset.attach(frames);
  }

  /// The writer to the inference worker the daemon assigned a request to, made on its first
  /// request and waited for (up to service.heartbeat_timeout_s) until it matches that worker's
  /// reader. Null when it did not match: the worker is gone or cannot be reached from here.
  dds::Writer<graspd_v1_PreparedFrame>* outlet(uint64_t instance) {
    const auto now = Clock::now();
    for (auto it = outlets.begin(); it != outlets.end();) {
      it = it->first != instance && now - it->second->last_used > kOutletIdle ? outlets.erase(it) : std::next(it);
    }
    auto& o = outlets[instance];
    if (!o) {
      o = std::make_unique<InferenceOutlet>(participant, instance);
      spdlog::info("frames for inference worker {:016x} on '{}'", instance, topics::prepared_frame_topic(instance));
    }
    o->last_used = now;
    const auto deadline = now + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(config.service.heartbeat_timeout_s));
    while (o->writer.matched() == 0 && Clock::now() < deadline && !shutdown_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return o->writer.matched() > 0 ? &o->writer : nullptr;
  }

  void serve(const graspd_v1_WorkerFrame& wf) {
    const auto start = std::chrono::steady_clock::now();
    const graspd_v1_DepthFrame& f = wf.frame;
    const uint64_t id = f.request_id;
    link.accepted(id);
    const HeaderCopy header(f.header);

    auto prepared_frame = stage.prepare_frame(view_of(f), wire::to_string(f.stream_id));
    if (!prepared_frame) {
      link.fail(id, header.lend(), graspd_v2_STATUS_INVALID_FRAME, prepared_frame.error());
      link.record(ms_since(start), false);
      return;
    }
    const ValidFrame& valid = prepared_frame->frame;
    const cv::Mat1f& depth = valid.depth;

    // The frame goes first: inference works on it while this worker builds the map, which the
    // planner needs only once the candidates are there (it joins the two by request id).
    graspd_v1_PreparedFrame out{};
    out.header = header.lend();
    out.request_id = id;
    out.camera.width = static_cast<uint32_t>(valid.camera.width);
    out.camera.height = static_cast<uint32_t>(valid.camera.height);
    const auto k = valid.camera.k();
    std::copy(k.begin(), k.end(), out.camera.k);
    const std::string no_distortion;  // perception removed it
    out.camera.distortion_model = wire::lend(no_distortion);
    isometry_to_row_major(valid.T_base_camera, out.T_base_camera);
    wire::lend(out.depth, depth.ptr<float>(0), depth.total());
    if (!valid.target.empty()) {
      out.target.kind = graspd_v1_TARGET_MASK;
      wire::lend(out.target.mask, valid.target.data, valid.target.total());
    } else {
      out.target.kind = graspd_v1_TARGET_NONE;
    }
    const std::string perception_stage = to_string(Timing::Perception);
    std::vector<graspd_v1_StageTiming> timings{{wire::lend(perception_stage), ms_since(start)}};
    wire::lend(out.timings, timings);
    auto* to_inference = outlet(wf.inference);
    if (!to_inference) {
      link.fail(id, header.lend(), graspd_v2_STATUS_UNAVAILABLE,
                fmt::format("the inference worker it was assigned to ({:016x}) cannot be reached from perception: "
                            "its reader on '{}' did not match within {} s",
                            wf.inference, topics::prepared_frame_topic(wf.inference),
                            config.service.heartbeat_timeout_s));
      link.record(ms_since(start), false);
      return;
    }
    to_inference->write(out);

    stage.build_map(*prepared_frame);
    const std::vector<uint8_t> bytes = serialize_octree(*prepared_frame->map);
    graspd_v1_CollisionMap map{};
    map.request_id = id;
    map.stream_id = f.stream_id;
    map.resolution = config.perception.octomap_resolution;
    map.build_ms = prepared_frame->map_ms;
    wire::lend(map.octree, bytes);
    map.camera = out.camera;
    isometry_to_row_major(valid.T_base_camera, map.T_base_camera);
    map.sight_block = static_cast<uint32_t>(prepared_frame->sight.block());
    const std::vector<uint16_t> sight_mm = prepared_frame->sight.nearest_mm();
    wire::lend(map.sight_mm, sight_mm);
    maps.write(map);
    const double total_ms = ms_since(start);
    link.record(total_ms, true);
    spdlog::debug("request {}: prepared {} valid pixels, map {} leaves ({} bytes) in {:.1f} ms", id,
                  prepared_frame->valid_pixels, prepared_frame->map->getNumLeafNodes(), bytes.size(), total_ms);
  }

  void run() {
    spdlog::info("perception ready: frames on '{}'", topics::kWorkerFrame);
    // Connected once the planner reads the maps (each inference worker's frames have a writer of
    // their own, made with its first request).
    link.start_heartbeats([this] { return maps.matched() > 0; });
    while (!shutdown_requested()) {
      waitset.wait(std::chrono::milliseconds(50));
      frames.take_each([&](const graspd_v1_WorkerFrame& wf) {
        link.guarded(wf.frame.request_id, wf.frame.header, [&] { serve(wf); });
      });
    }
    link.stop_heartbeats();
    spdlog::info("perception stopping (signal {})", shutdown_signal());
  }
};

PerceptionNode::PerceptionNode(dds::Participant& participant, const Config& config)
    : impl_(std::make_unique<Impl>(participant, config)) {}
PerceptionNode::~PerceptionNode() = default;
void PerceptionNode::run() { impl_->run(); }

}  // namespace graspd::perception
