#include "graspd/inference/inference_node.hpp"

#include <spdlog/spdlog.h>

#include "graspd/common/endpoints.hpp"
#include "graspd/common/grasp_wire.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/common/stages.hpp"
#include "graspd/common/topics.hpp"
#include "graspd/common/worker.hpp"
#include "graspd/inference/inference_stage.hpp"

namespace graspd::inference {

struct InferenceNode::Impl {
  const Config& config;
  InferenceStage stage;  // the same code graspd-bench --in-process runs
  WorkerLink link;
  dds::Reader<graspd_v1_PreparedFrame> frames;  // on its own topic: the daemon assigns
  dds::Writer<graspd_v1_GraspCandidates> candidates;
  dds::WaitSet waitset;

  Impl(dds::Participant& p, const Config& c)
      : config(c),
        stage(c.inference, c.gripper),
        link(p, Worker::Inference, c.service.heartbeat_period_s),
        frames(p, endpoints::prepared_frame(link.instance())),
        candidates(p, endpoints::candidates()),
        waitset(p) {
    waitset.attach(frames);
  }

  void serve(const graspd_v1_PreparedFrame& f) {
    const auto start = std::chrono::steady_clock::now();
    link.accepted(f.request_id);
    const int w = static_cast<int>(f.camera.width), h = static_cast<int>(f.camera.height);
    // Borrowed for the duration of this call: the sample stays on loan until serve() returns.
    const cv::Mat1f depth(h, w, const_cast<float*>(f.depth._buffer));
    const cv::Mat1b target = f.target.kind == graspd_v1_TARGET_MASK ? cv::Mat1b(h, w, f.target.mask._buffer) : cv::Mat1b();
    const std::vector<GraspProposal> grasps = stage.propose(depth, PinholeCamera::from_k(w, h, f.camera.k), target,
                                                            isometry_from_row_major(f.T_base_camera));
    std::vector<graspd_v1_Grasp> wire_grasps;
    wire_grasps.reserve(grasps.size());
    for (const auto& g : grasps) wire_grasps.push_back(to_wire(g));
    graspd_v1_GraspCandidates out{};
    out.header = f.header;
    out.request_id = f.request_id;
    std::copy(std::begin(f.T_base_camera), std::end(f.T_base_camera), out.T_base_camera);
    const std::string name = stage.proposer_name(), stage_name = to_string(Timing::Inference);
    out.proposer = wire::lend(name);
    wire::lend(out.grasps, wire_grasps);
    std::vector<graspd_v1_StageTiming> timings(f.timings._buffer, f.timings._buffer + f.timings._length);
    const double ms = ms_since(start);
    timings.push_back({wire::lend(stage_name), ms});
    wire::lend(out.timings, timings);
    candidates.write(out);
    link.record(ms, true);
    spdlog::debug("request {}: {} proposals in {:.1f} ms", f.request_id, wire_grasps.size(), ms);
  }

  void run() {
    const std::string model = stage.proposer_model();
    spdlog::info("inference ready: proposer '{}'{}, {} threads; frames on '{}'", stage.proposer_name(),
                 model.empty() ? "" : ", model " + model, config.inference.threads,
                 topics::prepared_frame_topic(link.instance()));
    // The heartbeat names the proposer and its model (the daemon's status shows both).
    link.start_heartbeats([this] { return candidates.matched() > 0; }, stage.proposer_name(), model);
    while (!shutdown_requested()) {
      waitset.wait(std::chrono::milliseconds(50));
      frames.take_each(
          [&](const graspd_v1_PreparedFrame& f) { link.guarded(f.request_id, f.header, [&] { serve(f); }); });
    }
    link.stop_heartbeats();
    spdlog::info("inference stopping (signal {})", shutdown_signal());
  }
};

InferenceNode::InferenceNode(dds::Participant& participant, const Config& config)
    : impl_(std::make_unique<Impl>(participant, config)) {}
InferenceNode::~InferenceNode() = default;
void InferenceNode::run() { impl_->run(); }

}  // namespace graspd::inference
