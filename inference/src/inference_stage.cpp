#include "graspd/inference/inference_stage.hpp"

#include "graspd/inference/proposer.hpp"

namespace graspd::inference {

InferenceStage::InferenceStage(const InferenceConfig& inference, const GripperConfig& gripper)
    : proposer_(make_proposer(inference, gripper)) {}
InferenceStage::~InferenceStage() = default;

std::vector<GraspProposal> InferenceStage::propose(const cv::Mat1f& depth, const PinholeCamera& camera,
                                                   const cv::Mat1b& target, const Eigen::Isometry3d& T_base_camera) {
  std::vector<GraspProposal> grasps = proposer_->propose({depth, camera, target});
  std::vector<GraspProposal> out;
  out.reserve(grasps.size());
  for (auto& g : grasps) {
    if (!target.empty() && target(g.v, g.u) == 0) continue;
    g.set_base_from_camera(T_base_camera);
    out.push_back(g);
  }
  return out;
}

std::string InferenceStage::proposer_name() const { return proposer_->name(); }
std::string InferenceStage::proposer_model() const { return proposer_->model(); }

}  // namespace graspd::inference
