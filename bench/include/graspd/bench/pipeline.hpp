#pragma once
/// @file
/// The service's pipeline in one process (docs/architecture.md "One pipeline"): the perception, inference
/// and planner stages chained exactly as graspd's three workers chain them over DDS, on a frame
/// exactly as a client sends it. graspd-bench --in-process runs it, so its figures are figures of
/// the service; it builds without DDS.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <tl/expected.hpp>

#include "graspd/common/grasp.hpp"
#include "graspd/config/config.hpp"
#include "graspd/formats/frame.hpp"
#include "graspd/formats/result.hpp"
#include "graspd/perception/depth_frame.hpp"
#include "graspd/planner/arm_planner.hpp"

namespace octomap {
class OcTree;
}
namespace graspd::perception {
class PerceptionStage;
}
namespace graspd::inference {
class InferenceStage;
}
namespace graspd::planner {
class PlannerStage;
class Scene;
}

namespace graspd::bench {

/// The frame as graspd-perception sees it after the wire, the same fields graspctl sends: a view of
/// `r`'s camera and of `depth` (r.depth, continuous) and `mask` (empty: r.target_box or no target).
/// It borrows both buffers.
perception::DepthFrameView frame_view(const formats::DepthRequest& r, const cv::Mat& depth, const cv::Mat1b& mask = {});

/// graspd's answer to one frame, with what the service's logs and timings show.
struct PipelineAnswer {
  std::vector<GraspProposal> grasps;     ///< as graspd answers: collision-free first, best first
  size_t clear = 0;                      ///< the first `clear` grasps are collision-free
  size_t proposals = 0;                  ///< what the proposer returned (on target)
  std::map<std::string, int> rejected;   ///< planner rejections by reason ("approach collides", ...)
  size_t backed_off = 0;                 ///< candidates the planner took planner.back_off back (clear there)
  size_t turned = 0;                     ///< candidates the planner took turned (planner.turn_step_deg)
  size_t through_unseen = 0;             ///< clear grasps approaching through unseen space (planner.unseen_space prefer)
  cv::Mat1f depth;                       ///< the depth inference saw (metres, averaged, clipped)
  double perception_ms = 0, collision_map_ms = 0, inference_ms = 0, planner_ms = 0;
  /// With planner.arm.enabled, one per grasp (planner::Plan::arm): the arm's motion or nullopt.
  std::vector<std::optional<planner::ArmPlan>> arm;
  std::vector<planner::GraspChoice> choices;  ///< with the arm, one per grasp: its orientation's choice
  size_t reachable = 0;     ///< the first `reachable` grasps have a planned arm motion
  double arm_world_ms = 0;  ///< part of planner_ms
  std::shared_ptr<const octomap::OcTree> map;  ///< the frame's collision map (base frame)
};

class Pipeline {
 public:
  /// @throws ConfigError when a stage cannot be built (unknown proposer, ...)
  explicit Pipeline(const Config& config);
  ~Pipeline();

  /// Answers one request as graspd would; the error is the message graspd answers an invalid
  /// frame with.
  tl::expected<PipelineAnswer, std::string> answer(const formats::DepthRequest& request);
  /// Only what a frame adds to its stream's kept map (perception.map kept): perception, then the
  /// scene; no proposals, no plan. Returns the note of a frame that was not fused ("" when it was),
  /// or the invalid frame's message.
  tl::expected<std::string, std::string> look(const formats::DepthRequest& request);
  /// Forgets a stream's kept map (graspctl map clear).
  void clear_map(const std::string& stream_id);
  /// The proposer's name, as the service status reports it.
  std::string proposer_name() const;

 private:
  std::unique_ptr<perception::PerceptionStage> perception_;
  std::unique_ptr<inference::InferenceStage> inference_;
  std::unique_ptr<planner::PlannerStage> planner_;
  std::unique_ptr<planner::Scene> scene_;
};

}  // namespace graspd::bench
