#include "graspd/bench/pipeline.hpp"

#include <chrono>

#include <octomap/OcTree.h>

#include "graspd/common/geometry.hpp"
#include "graspd/inference/inference_stage.hpp"
#include "graspd/perception/perception_stage.hpp"
#include "graspd/planner/planner_stage.hpp"
#include "graspd/planner/scene.hpp"

namespace graspd::bench {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

perception::DepthFrameView frame_view(const formats::DepthRequest& r, const cv::Mat& depth, const cv::Mat1b& mask) {
  perception::DepthFrameView v;
  v.width = static_cast<uint32_t>(depth.cols);
  v.height = static_cast<uint32_t>(depth.rows);
  v.camera_width = static_cast<uint32_t>(r.camera.width);
  v.camera_height = static_cast<uint32_t>(r.camera.height);
  v.k = r.camera.k;
  v.d = r.camera.d;
  v.distortion_model = r.camera.distortion_model;
  isometry_to_row_major(r.camera.T_base_camera, v.T_base_camera.data());
  v.encoding = depth.type() == CV_32FC1 ? "32FC1" : depth.type() == CV_16UC1 ? "16UC1" : "unsupported";
  v.step = static_cast<uint32_t>(depth.cols * depth.elemSize());
  v.data = depth.data;
  v.data_size = depth.total() * depth.elemSize();
  if (r.target_box) {
    v.target_kind = 1;
    v.target_box = {static_cast<uint32_t>(r.target_box->x), static_cast<uint32_t>(r.target_box->y),
                    static_cast<uint32_t>(r.target_box->width), static_cast<uint32_t>(r.target_box->height)};
  } else if (!mask.empty()) {
    v.target_kind = 2;
    v.target_mask = mask.data;
    v.target_mask_size = mask.total();
  }
  return v;
}

Pipeline::Pipeline(const Config& config)
    : perception_(std::make_unique<perception::PerceptionStage>(config.perception, config.planner.reads_unseen_space())),
      inference_(std::make_unique<inference::InferenceStage>(config.inference, config.gripper)),
      planner_(std::make_unique<planner::PlannerStage>(config.gripper, config.planner)),
      scene_(std::make_unique<planner::Scene>(config.perception, config.planner.scene, planner_->arm())) {}
Pipeline::~Pipeline() = default;

std::string Pipeline::proposer_name() const { return inference_->proposer_name(); }

tl::expected<std::string, std::string> Pipeline::look(const formats::DepthRequest& request) {
  const cv::Mat depth = request.depth.isContinuous() ? request.depth : request.depth.clone();
  auto prepared = perception_->prepare(frame_view(request, depth, cv::Mat1b()), request.stream_id);
  if (!prepared) return tl::unexpected(prepared.error());
  const double stamp_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  return scene_->update(request.stream_id, *prepared->map, prepared->frame.T_base_camera, stamp_s).note;
}

void Pipeline::clear_map(const std::string& stream_id) { scene_->clear(stream_id); }

tl::expected<PipelineAnswer, std::string> Pipeline::answer(const formats::DepthRequest& request) {
  const cv::Mat depth = request.depth.isContinuous() ? request.depth : request.depth.clone();
  const cv::Mat1b mask = request.target_mask.empty() || request.target_mask.isContinuous()
                             ? request.target_mask
                             : cv::Mat1b(request.target_mask.clone());
  auto prepared = perception_->prepare(frame_view(request, depth, mask), request.stream_id);
  if (!prepared) return tl::unexpected(prepared.error());
  PipelineAnswer a;
  a.perception_ms = prepared->prepare_ms;
  a.collision_map_ms = prepared->map_ms;
  const auto& frame = prepared->frame;
  const auto t_inference = std::chrono::steady_clock::now();
  std::vector<GraspProposal> candidates =
      inference_->propose(frame.depth, frame.camera, frame.target, frame.T_base_camera);
  a.inference_ms = ms_since(t_inference);
  a.proposals = candidates.size();
  const auto t_planner = std::chrono::steady_clock::now();
  // As graspd-planner: the frame's own map, or with perception.map kept its stream's.
  const double stamp_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const planner::SceneUse use = scene_->update(request.stream_id, *prepared->map, frame.T_base_camera, stamp_s);
  const planner::SeenSpace seen{&prepared->sight, use.kept ? scene_->map(request.stream_id) : nullptr};
  planner::Plan plan = planner_->plan(*use.map, std::move(candidates), nullptr, &seen);
  a.planner_ms = ms_since(t_planner);
  a.grasps = std::move(plan.grasps);
  a.clear = plan.clear;
  a.arm = std::move(plan.arm);
  a.choices = std::move(plan.choices);
  a.reachable = plan.reachable;
  a.backed_off = plan.backed_off;
  a.turned = plan.turned;
  a.through_unseen = plan.through_unseen;
  a.arm_world_ms = plan.arm_world_ms;
  a.map = std::move(prepared->map);
  for (const auto& [check, n] : plan.rejected) a.rejected[planner::to_string(check)] += n;
  a.depth = frame.depth;
  return a;
}

}  // namespace graspd::bench
