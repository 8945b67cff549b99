#pragma once
/// @file
/// The inference stage of the one pipeline (docs/architecture.md "One pipeline"): a prepared frame in, grasp proposals in
/// the camera and the base frame out, without DDS. graspd-inference and graspd-bench --in-process
/// both call it.

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "graspd/common/config.hpp"
#include "graspd/common/geometry.hpp"
#include "graspd/common/grasp.hpp"
#include "graspd/inference/config.hpp"

namespace graspd::inference {

class Proposer;

class InferenceStage {
 public:
  /// @throws ConfigError when the configured proposer cannot be built
  InferenceStage(const InferenceConfig& inference, const GripperConfig& gripper);
  ~InferenceStage();

  /// The proposer's grasps for one frame (depth in metres, NaN = no reading), best first, with
  /// their base-frame poses; with a target (non-zero = on target), only grasps whose visible
  /// contact lies on it, whatever the proposer (target-driven grasping, thesis §5.6).
  std::vector<GraspProposal> propose(const cv::Mat1f& depth, const PinholeCamera& camera, const cv::Mat1b& target,
                                     const Eigen::Isometry3d& T_base_camera);
  /// The proposer's name, as the service status reports it.
  std::string proposer_name() const;
  /// The proposer's model (file and fingerprint); "" for the analytic and random proposers.
  std::string proposer_model() const;

 private:
  std::unique_ptr<Proposer> proposer_;
};

}  // namespace graspd::inference
