#include "graspd/inference/random_proposer.hpp"

#include <algorithm>
#include <cmath>

namespace graspd::inference {

RandomProposer::RandomProposer(const InferenceConfig& inference, const GripperConfig& gripper)
    : config_(inference), gripper_(gripper), rng_(inference.random_seed) {}

std::vector<GraspProposal> RandomProposer::propose(const DepthInput& input) {
  std::vector<cv::Point> visible;
  for (int v = 0; v < input.depth.rows; ++v)
    for (int u = 0; u < input.depth.cols; ++u)
      if (!std::isnan(input.depth(v, u)) && (input.target.empty() || input.target(v, u) != 0)) visible.emplace_back(u, v);
  std::vector<GraspProposal> out;
  if (visible.empty()) return out;
  std::uniform_int_distribution<size_t> pick(0, visible.size() - 1);
  std::uniform_real_distribution<double> width(0.0, gripper_.max_opening);
  std::uniform_real_distribution<double> confidence(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int i = 0; i < config_.nms.max_proposals; ++i) {
    const cv::Point p = visible[pick(rng_)];
    GraspProposal g;
    g.u = p.x;
    g.v = p.y;
    g.contact_camera = input.camera.deproject(p.x, p.y, input.depth(p.y, p.x));
    // A uniformly random rotation: a normalised 4-D Gaussian is uniform on the quaternion sphere.
    const Eigen::Quaterniond q(gauss(rng_), gauss(rng_), gauss(rng_), gauss(rng_));
    g.T_camera_grasp.linear() = q.normalized().toRotationMatrix();
    g.width = width(rng_);
    g.T_camera_grasp.translation() = g.contact_camera + 0.5 * g.width * g.T_camera_grasp.linear().col(0);
    g.confidence = confidence(rng_);
    out.push_back(g);
  }
  std::sort(out.begin(), out.end(), [](const GraspProposal& a, const GraspProposal& b) { return a.confidence > b.confidence; });
  return out;
}

}  // namespace graspd::inference
