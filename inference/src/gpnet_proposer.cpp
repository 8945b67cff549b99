#include "graspd/inference/gpnet_proposer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include <opencv2/core/utility.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "graspd/common/gripper.hpp"
#include "graspd/inference/nms.hpp"
#include "graspd/inference/refinement.hpp"

namespace graspd::inference {

struct GpnetProposer::Net {
  cv::dnn::Net dnn;
  // Kept from frame to frame: fresh megabyte buffers cost page faults on every frame.
  cv::Mat1f padded;
  cv::Mat blob, head;
  cv::Mat1f quality, dilated;
  // The far model's (inference.gpnet.far_model): its network, input, head and quality.
  std::optional<GpnetModelInfo> far_info;
  cv::dnn::Net far_dnn;
  cv::Mat far_blob, far_head;
  cv::Mat1f far_quality;
};

namespace {
/// Whether any reading of `depth` lies in (lo, hi]: a scan that stops at the first, with no
/// per-frame masks (no reading: NaN, which is in no range).
bool any_reading_in(const cv::Mat1f& depth, double lo, double hi) {
  for (int v = 0; v < depth.rows; ++v) {
    const float* row = depth[v];
    for (int u = 0; u < depth.cols; ++u) {
      if (row[u] > lo && row[u] <= hi) return true;
    }
  }
  return false;
}
}  // namespace

Eigen::Matrix3d gpnet_grasp_rotation(const Eigen::Quaterniond& q, const Eigen::Vector3d& contact_camera, double width) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  if ((contact_camera + width * T.linear().col(0)).norm() < contact_camera.norm()) T = flipped_about_approach(T);
  return T.linear();
}

GpnetProposer::GpnetProposer(const InferenceConfig& inference, const GripperConfig& gripper)
    : config_(inference),
      gripper_(gripper),
      info_(read_gpnet_model_info(gpnet_model_path(inference))),
      net_(std::make_unique<Net>()) {
  check_gpnet_gripper(info_, gripper);
  threshold_ = inference.gpnet.threshold > 0 ? inference.gpnet.threshold
                                             : (info_.threshold > 0 ? info_.threshold : inference.nms.threshold);
  net_->dnn = load_gpnet_net(info_);
  net_->far_info = read_gpnet_far_model_info(inference, info_, gripper);
  if (net_->far_info) net_->far_dnn = load_gpnet_net(*net_->far_info);
  // OpenCV's thread pool is the process's: graspd-inference runs this proposer only.
  cv::setNumThreads(inference.threads);
}

GpnetProposer::~GpnetProposer() = default;

std::string GpnetProposer::model() const { return model_name(info_, net_->far_info); }

std::vector<GraspProposal> GpnetProposer::propose(const DepthInput& in) {
  const cv::Mat1f& depth = in.depth;
  // The network halves the image four times (after its input pooling): pad with "no reading".
  const int stride = info_.output_stride;
  const int m = info_.size_multiple;
  const int rows = (depth.rows + m - 1) / m * m, cols = (depth.cols + m - 1) / m * m;
  const cv::Mat1f* frame = &depth;
  if (rows != depth.rows || cols != depth.cols) {
    cv::copyMakeBorder(depth, net_->padded, 0, rows - depth.rows, 0, cols - depth.cols, cv::BORDER_CONSTANT,
                       cv::Scalar(std::nan("")));
    frame = &net_->padded;
  }
  const auto forward = [&](cv::dnn::Net& dnn, const GpnetInputConfig& input, cv::Mat& blob, cv::Mat& out) {
    blob.create(std::vector<int>{1, kGpnetInputChannels, rows, cols}, CV_32F);
    prepare_gpnet_input(*frame, input, blob.ptr<float>());
    dnn.setInput(blob, "input");
    out = dnn.forward("head");
    if (out.total() != static_cast<size_t>(kGpnetHeadChannels) * static_cast<size_t>(rows / stride) *
                           static_cast<size_t>(cols / stride)) {
      throw std::runtime_error("gpnet: the model's head has " + std::to_string(out.total()) + " values, not " +
                               std::to_string(kGpnetHeadChannels) + " channels at 1/" + std::to_string(stride) +
                               " of the frame");
    }
    return GpnetHead(out.ptr<float>(), rows, cols, stride);
  };
  cv::Mat& blob = net_->blob;
  const GpnetHead head = forward(net_->dnn, info_.input, blob, net_->head);
  // Readings beyond the model's range are the far model's, where the frame has any.
  const double near_max = info_.input.max_depth;
  std::optional<GpnetHead> far_head;
  if (net_->far_info && any_reading_in(*frame, near_max, net_->far_info->input.max_depth)) {
    far_head = forward(net_->far_dnn, net_->far_info->input, net_->far_blob, net_->far_head);
    far_head->quality_logits(net_->far_quality);
  }
  const auto is_far = [&](int u, int v) { return far_head && (*frame)(v, u) > near_max; };

  // The quality (as a logit: the sigmoid keeps the order) where a contact may be: a reading in
  // range (the input's validity plane), inside the target.
  const float* valid = blob.ptr<float>() + static_cast<size_t>(rows) * static_cast<size_t>(cols);
  const float* far_valid =
      far_head ? net_->far_blob.ptr<float>() + static_cast<size_t>(rows) * static_cast<size_t>(cols) : nullptr;
  const float nowhere = -std::numeric_limits<float>::infinity();
  // The padding has no readings: it is "nowhere" too, so the 3x3 maxima below (which see past
  // the frame's edge into it) are the frame's own.
  head.quality_logits(net_->quality);
  for (int v = 0; v < rows; ++v) {
    const float* valid_row = valid + static_cast<size_t>(v) * static_cast<size_t>(cols);
    const float* far_valid_row = far_valid ? far_valid + static_cast<size_t>(v) * static_cast<size_t>(cols) : nullptr;
    const uint8_t* target_row = in.target.empty() || v >= depth.rows ? nullptr : in.target[v];
    float* row = net_->quality[v];
    for (int u = 0; u < cols; ++u) {
      const bool far = is_far(u, v);
      if (far) row[u] = net_->far_quality(v, u);
      const bool read = (far ? far_valid_row[u] : valid_row[u]) != 0.0f;
      if (!read || (target_row && u < depth.cols && target_row[u] == 0)) row[u] = nowhere;
    }
  }
  const cv::Mat1f q = net_->quality(cv::Rect(0, 0, depth.cols, depth.rows));
  // Local maxima (3x3) above the threshold are the candidates; NMS keeps them apart.
  const float threshold_logit = std::log(static_cast<float>(threshold_) / (1.0f - static_cast<float>(threshold_)));
  cv::Mat1f& dilated = net_->dilated;
  cv::dilate(q, dilated, cv::Mat());
  std::vector<GraspProposal> candidates;
  for (int v = 0; v < q.rows; ++v)
    for (int u = 0; u < q.cols; ++u) {
      const float c = q(v, u);
      if (c < threshold_logit || c < dilated(v, u)) continue;
      const GpnetHead::Pixel p = is_far(u, v) ? far_head->at(u, v) : head.at(u, v);
      const Eigen::Quaterniond r(p.rotation[0], p.rotation[1], p.rotation[2], p.rotation[3]);
      if (r.norm() < 0.5) continue;  // the network gave no orientation here
      GraspProposal g;
      g.u = u;
      g.v = v;
      g.confidence = p.quality;
      g.contact_camera = in.camera.deproject(u, v, depth(v, u));
      g.width = std::clamp(static_cast<double>(p.width), 0.0, 1.0) * gripper_.max_opening;
      g.T_camera_grasp.linear() = gpnet_grasp_rotation(r, g.contact_camera, g.width);
      g.T_camera_grasp.translation() = g.contact_camera + 0.5 * g.width * g.T_camera_grasp.linear().col(0);
      candidates.push_back(g);
    }
  NmsConfig nms = config_.nms;
  nms.threshold = threshold_;
  if (!config_.gpnet.refine.enabled) return suppress_non_maxima(std::move(candidates), nms);
  // Refined after the suppression (a grasp's refinement costs a few dozen plane fits), from a
  // longer list, so that the ones refinement drops leave room for the next best.
  nms.max_proposals *= 3;
  std::vector<GraspProposal> refined;
  for (const GraspProposal& g : suppress_non_maxima(std::move(candidates), nms)) {
    if (auto r = refine_grasp(g, depth, in.camera, config_.gpnet.refine, gripper_.max_opening)) {
      refined.push_back(r->grasp);
      if (static_cast<int>(refined.size()) >= config_.nms.max_proposals) break;
    }
  }
  return refined;
}

}  // namespace graspd::inference
