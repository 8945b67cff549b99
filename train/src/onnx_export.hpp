#pragma once
/// @file
/// Writes GP-net+ as an ONNX model (opset 11) that OpenCV DNN runs, from gpnet_ops() and the
/// trained weights with batch norm folded into the convolutions (docs/architecture.md: the operators OpenCV
/// 4.6 loads). One input "input" (N, 2, H, W); one output "head" (N, 6, H / 4, W / 4), the ops up
/// to the last but one: the meaning of its channels is in graspd/inference/gpnet_input.hpp.
/// Its metadata_props carry what the runtime checks (gpnet_model_info.hpp). No libtorch here.

#include <string>
#include <utility>
#include <vector>

#include <tl/expected.hpp>

#include "gpnet_net.hpp"

namespace graspd::train {

/// A convolution's weights after folding: weight (out, in / groups, k, k) row-major, bias (out).
struct FoldedConv {
  std::vector<float> weight;
  std::vector<float> bias;
};

struct OnnxModel {
  std::vector<NetOp> ops;
  std::vector<FoldedConv> convs;  ///< per op; empty for Up and Concat
  std::vector<std::pair<std::string, std::string>> metadata;
};

/// Writes the model to `path`; an error names what is inconsistent or unwritable.
tl::expected<void, std::string> write_gpnet_onnx(const std::string& path, const OnnxModel& model);

}  // namespace graspd::train
