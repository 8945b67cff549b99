#pragma once
/// @file
/// GP-net+ (thesis ch. 5) behind the Proposer interface, with OpenCV DNN only: the inference
/// process never links libtorch. The network scores every pixel as the visible contact of a grasp
/// and regresses the grasp's orientation and width there (gpnet_input.hpp); the proposer prepares
/// the depth, runs the network, keeps the local maxima of the quality above a threshold at least
/// nms.min_distance_px apart (thesis §5.3), and turns each into a grasp: contact deprojected,
/// TCP = contact + x * w / 2. Readings beyond the model's depth range are scored by a second model
/// trained to a farther range (inference.gpnet.far_model), where the frame has any.

#include <map>
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "graspd/inference/gpnet_input.hpp"
#include "graspd/inference/gpnet_model.hpp"
#include "graspd/inference/proposer.hpp"

namespace graspd::inference {

/// The grasp frame's rotation (camera frame) of the network's quaternion `q` at the visible contact
/// `contact_camera`, for a grasp `width` wide: x runs from the visible contact to the other, which
/// lies no nearer the camera. A parallel jaw turned 180 deg about its approach is the same grasp,
/// and the training counts both as one, so an x that runs back toward the camera is read turned.
Eigen::Matrix3d gpnet_grasp_rotation(const Eigen::Quaterniond& q, const Eigen::Vector3d& contact_camera, double width);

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
