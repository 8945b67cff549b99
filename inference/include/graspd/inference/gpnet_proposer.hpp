#pragma once
/// @file
/// GP-net+ (thesis ch. 5) behind the Proposer interface, with OpenCV DNN only: the inference
/// process never links libtorch. The network scores every pixel as the visible contact of a grasp
/// and regresses the grasp's orientation and width there (gpnet_input.hpp); the proposer prepares
/// the depth, runs the network, keeps the local maxima of the quality above a threshold at least
/// nms.min_distance_px apart (thesis §5.3), and turns each into a grasp: contact deprojected,
/// TCP = contact + x * w / 2.

#include <map>
#include <memory>
#include <string>

#include "graspd/inference/gpnet_input.hpp"
#include "graspd/inference/gpnet_model.hpp"
#include "graspd/inference/proposer.hpp"

namespace graspd::inference {

class GpnetProposer final : public Proposer {
 public:
  /// Loads the model and checks it against the gripper (its widths are shares of max_opening).
  /// The input is prepared with the model's own depth range.
  /// @throws ConfigError when the file is missing, corrupt or made for another gripper
  GpnetProposer(const InferenceConfig& inference, const GripperConfig& gripper);
  ~GpnetProposer() override;
  std::vector<GraspProposal> propose(const DepthInput& input) override;
  std::string name() const override { return "gpnet"; }
  std::string model() const override;
  const GpnetModelInfo& info() const { return info_; }
  /// The quality threshold in use (the configuration's, else the model's).
  double threshold() const { return threshold_; }

 private:
  struct Net;
  InferenceConfig config_;
  GripperConfig gripper_;
  GpnetModelInfo info_;
  double threshold_ = 0;
  std::unique_ptr<Net> net_;
};

}  // namespace graspd::inference
