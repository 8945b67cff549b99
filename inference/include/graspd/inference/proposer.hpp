#pragma once
/// @file
/// The Proposer interface: one depth image in, grasp proposals (GP-net representation, camera
/// frame) out: GP-net+ (gpnet_proposer.hpp), the analytic baseline and the random floor.

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "graspd/common/config.hpp"
#include "graspd/common/geometry.hpp"
#include "graspd/common/grasp.hpp"
#include "graspd/inference/config.hpp"

namespace graspd::inference {

/// What a proposer sees: depth in metres (NaN = no reading), an ideal pinhole camera, and an
/// optional target mask (non-zero = a contact may lie here; empty = anywhere).
struct DepthInput {
  cv::Mat1f depth;
  PinholeCamera camera;
  cv::Mat1b target;
};

class Proposer {
 public:
  virtual ~Proposer() = default;
  /// Proposals in the camera frame, best first, at most nms.max_proposals of them.
  virtual std::vector<GraspProposal> propose(const DepthInput& input) = 0;
  /// The name reported in the service status ("analytic", ...).
  virtual std::string name() const = 0;
  /// The model it runs, as the service status reports it (file and fingerprint); "" for none.
  virtual std::string model() const { return ""; }
};

/// Builds the proposer the configuration names.
/// @throws ConfigError when it cannot be built (unknown name, model missing)
std::unique_ptr<Proposer> make_proposer(const InferenceConfig& inference, const GripperConfig& gripper);

}  // namespace graspd::inference
