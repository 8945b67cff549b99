#pragma once
/// @file
/// An analytic antipodal proposer on one depth image, in the spirit of Dex-Net's antipodal
/// sampler and GPD's candidate generation, producing GP-net grasps (visible contact + closing
/// axis into the object + approach):
///   1. normals from central differences of the point map, edges rejected by the second difference;
///   2. a contact candidate on every sample_stride_px-th valid pixel, closing axis x = -normal;
///   3. the 12 hinge rotations about x (thesis §4.3); each is tested against the observed points:
///      something must lie between the fingers, the opposite extent along x (the width) must fit
///      the gripper, and fingers and palm must be clear; of the clear ones the approach most
///      aligned with the camera ray wins;
///   4. a score from pad coverage, approach alignment, friction-cone antipodality of the observed
///      far side and width margin; NMS in pixel space; the survivors are re-evaluated at full
///      pixel resolution for an exact width.

#include "graspd/common/gripper.hpp"
#include "graspd/inference/proposer.hpp"

namespace graspd::inference {

/// Per-pixel camera-frame points and unit normals facing the camera (NaN where unknown).
struct SurfaceMaps {
  cv::Mat3f points;
  cv::Mat3f normals;
  cv::Mat1i segments;               ///< convex-segment label per pixel, -1 = none
  std::vector<char> graspable;      ///< per label: not a plane (something to close on)
};

/// Points and normals of a depth image (normals: central differences over +-radius px, NaN where
/// the stencil crosses an edge, i.e. |second difference| > max_jump).
SurfaceMaps compute_surface_maps(const cv::Mat1f& depth, const PinholeCamera& camera, int radius, double max_jump);

/// Splits the surface into convex segments (without any notion of a table): neighbours join when
/// their depth is continuous and the surface between them is flat or convex,
/// (n_q - n_p).(q - p) >= -tolerance |q - p|; concave creases (an object standing on a support,
/// a box against a wall) and depth jumps separate segments. Pixels without a normal take the
/// label of a depth-continuous neighbour. A segment is graspable unless it is a plane (its
/// points' smallest principal deviation is below min_thickness).
void label_convex_segments(SurfaceMaps& maps, double max_jump, double concavity_tolerance, double min_thickness);

/// Edge-preserving smoothing of depth (bilateral; diameter 0 = none), missing readings kept missing.
cv::Mat1f smooth_depth(const cv::Mat1f& depth, int diameter_px, double depth_sigma);

class AnalyticProposer final : public Proposer {
 public:
  AnalyticProposer(const InferenceConfig& inference, const GripperConfig& gripper);
  std::vector<GraspProposal> propose(const DepthInput& input) override;
  std::string name() const override { return "analytic"; }

 private:
  /// Tests the contact at (u, v) over the hinge rotations; false when no rotation is feasible.
  bool evaluate(const SurfaceMaps& maps, const PinholeCamera& camera, int u, int v, int stride,
                GraspProposal& out) const;

  InferenceConfig config_;
  GripperConfig gripper_;
  GripperGeometry open_;  ///< the gripper as it approaches and closes (graspd/common/gripper.hpp)
};

}  // namespace graspd::inference
