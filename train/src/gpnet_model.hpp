#pragma once
/// @file
/// The libtorch side of GP-net+: the module built from gpnet_ops(), the GP-net loss on labelled
/// pixels (thesis §4.2, eq. 4.1) and the validation metrics. Only graspd-train includes this.

#include <array>
#include <memory>
#include <string>

#include <torch/torch.h>

#include "gpnet_net.hpp"
#include "onnx_export.hpp"
#include "training_data.hpp"

namespace graspd::train {

class GpnetImpl : public torch::nn::Module {
 public:
  explicit GpnetImpl(const NetArch& arch = {});
  /// input (N, 2, H, W), H and W multiples of size_multiple() ->
  /// (N, 6, H, W): quality logit, quaternion (unnormalised), width logit.
  torch::Tensor forward(const torch::Tensor& input);
  /// The same before the last op's upsampling, (N, 6, H / s, W / s) with s = output_stride(): what
  /// the exported model gives.
  torch::Tensor head(const torch::Tensor& input);
  const NetArch& arch() const { return arch_; }
  /// The head is at 1/output_stride() of the input.
  int output_stride() const { return gpnet_output_stride(arch_); }
  /// The input's sides must be multiples of size_multiple().
  int size_multiple() const { return gpnet_size_multiple(arch_); }

  const std::vector<NetOp>& ops() const { return ops_; }
  /// Per op: its convolution and batch norm (empty holders for Up, Concat and Pool).
  torch::nn::Conv2d conv(size_t op) const { return convs_[op]; }
  torch::nn::BatchNorm2d batch_norm(size_t op) const { return norms_[op]; }

 private:
  torch::Tensor run(const torch::Tensor& input, size_t ops);
  NetArch arch_;
  std::vector<NetOp> ops_;
  std::vector<torch::nn::Conv2d> convs_;
  std::vector<torch::nn::BatchNorm2d> norms_;
};
TORCH_MODULE(Gpnet);

/// Bilinear upsampling by `scale` with half-pixel centres (ONNX Resize's, cv::resize's).
torch::Tensor upsample(const torch::Tensor& x, int scale);

/// What the head means, at full size: quality, rotation and width as graspd reads them (gpnet_input.hpp).
struct GpnetOutputs {
  torch::Tensor quality_logit;  ///< (N, H, W)
  torch::Tensor rotation;       ///< (N, 4, H, W), unit quaternions
  torch::Tensor width;          ///< (N, H, W), share of max_opening in [0, 1]
};
GpnetOutputs split_head(const torch::Tensor& head);

/// The targets of a batch (training_data.hpp), as tensors.
struct GpnetTargets {
  torch::Tensor label;     ///< (N, H, W) float: 0 unlabelled, 1 negative, 2 positive
  torch::Tensor rotation;  ///< (N, 4, H, W)
  torch::Tensor width;     ///< (N, H, W), share of max_opening
  /// Per positive pixel (P of them): its index in (N, H, W) flattened (int64), and (P, K, 4) its
  /// equally good orientations. Undefined: the label's orientation is the only one.
  torch::Tensor positive_index, equally_good;
};

/// The orientation the rotation loss fits at a positive pixel.
enum class RotationTarget {
  label,    ///< the label's one orientation (the first model's loss)
  nearest,  ///< the nearest of its equally good orientations (datagen::equally_good_orientations)
};

/// A batch (training_data.hpp) and tensors that view its memory: input (N, 2, H, W) and targets.
struct BatchTensors {
  Batch raw;  ///< owns the memory the tensors view
  torch::Tensor input;
  GpnetTargets target;
};
BatchTensors to_tensors(Batch batch);

struct LossConfig {
  double positive_weight = 100;  ///< a positive pixel's weight in the quality loss (GP-net+: 100 vs 1)
  /// lambda_r of thesis eq. 4.1, where it is 0.1; 1.0 fitted the orientation better here, and the
  /// shipped model was trained with it (models/gpnet.md)
  double rotation_weight = 1.0;
  double width_weight = 0.1;     ///< lambda_w (thesis eq. 4.1)
  RotationTarget rotation_target = RotationTarget::nearest;
};

struct LossParts {
  torch::Tensor total, quality, rotation, width;
};

/// Quality: binary cross-entropy at labelled pixels, positives weighted; rotation 1 - |q . q^| (q^
/// the label, or with RotationTarget::nearest the equally good orientation nearest q, where the
/// targets have them) and width |nu - nu^| at positives, each a mean over its pixels.
LossParts gpnet_loss(const GpnetOutputs& out, const GpnetTargets& target, const LossConfig& config);

/// Validation metrics at labelled pixels.
struct Metrics {
  double positives = 0, negatives = 0;          ///< labelled pixels seen
  double true_positives = 0, true_negatives = 0;  ///< quality >= 0.5 at positives, < 0.5 at negatives
  double rotation_error_deg = 0;                ///< summed at positives: 2 acos |q . q^|, q^ the label
  double nearest_rotation_error_deg = 0;        ///< the same to the nearest equally good orientation
  double width_error_m = 0;                     ///< summed at positives

  void add(const GpnetOutputs& out, const GpnetTargets& target, double max_opening);
  double balanced_accuracy() const;
  double mean_rotation_error_deg() const { return positives ? rotation_error_deg / positives : 0; }
  double mean_nearest_rotation_error_deg() const { return positives ? nearest_rotation_error_deg / positives : 0; }
  double mean_width_error_mm() const { return positives ? 1000 * width_error_m / positives : 0; }
};

/// The network with batch norm folded into its convolutions (running statistics), as the ONNX
/// writer takes it.
OnnxModel fold_for_export(Gpnet& net, const std::vector<std::pair<std::string, std::string>>& metadata);

/// An exported model run in OpenCV DNN, as graspd's gpnet proposer runs it.
class OnnxGpnet {
 public:
  /// The head of the model at `onnx_path` is at 1/output_stride of its input.
  /// @throws cv::Exception when the file is not a model OpenCV DNN can read
  OnnxGpnet(const std::string& onnx_path, int output_stride);
  ~OnnxGpnet();
  /// input (N, 2, H, W) -> the head (N, 6, H / s, W / s) in a tensor of its own (undefined when
  /// the model's output has another size).
  torch::Tensor head(const torch::Tensor& input);

 private:
  struct Net;
  std::unique_ptr<Net> net_;
  int stride_;
};

/// Runs one input (N, 2, H, W) through the module (eval mode) and through OpenCV DNN on the ONNX
/// file: the largest absolute difference of quality and width as graspd reads the heads, and of the
/// quaternion before its normalisation, relative to its length where that exceeds 1 (float
/// rounding is relative; infinity when their sizes differ).
/// Leaves the module in the mode it was in. per_output, when given, receives the three maxima
/// (quality, rotation, width).
double largest_onnx_difference(Gpnet& net, const std::string& onnx_path, const torch::Tensor& input,
                               std::array<double, 3>* per_output = nullptr);

}  // namespace graspd::train
