#pragma once
/// @file
/// GP-net+'s network for two CPU cores, as a list of operations that both the libtorch module
/// (gpnet_model.hpp) and the ONNX writer (onnx_export.hpp) are built from, so that what is trained
/// is exactly what is exported. A depthwise-separable encoder-decoder: a stride-2 stem, stages at
/// 1/4, 1/8 and 1/16 of the image, a bilinear decoder with skips at 1/8 and 1/4, a head at 1/4
/// upsampled x4 to the full image for the loss. With input pooling p (NetArch::input_pool) the
/// network first averages the input over p x p pixels and every stage is p times coarser: the head
/// at 1/(4p), upsampled x4p, or at 1/(2p) with a decoder level at the stem (NetArch::d0). The
/// exported network ends at the head, before the
/// upsampling (gpnet_input.hpp says why and how the runtime reads it). A learned stride-2 input
/// convolution (NetArch::input_conv) in place of the pooling makes the network coarser the same way.
/// Input and output conventions: graspd/inference/gpnet_input.hpp.

#include <string>
#include <vector>

namespace graspd::train {

struct NetOp {
  enum class Kind { Conv, Up, Concat, Pool };
  Kind kind = Kind::Conv;
  std::string name;
  int input = -1;  ///< index of the op whose output this takes; -1 = the network input
  int skip = -1;   ///< Concat: the second input (channels after `input`'s)
  int in = 0, out = 0;  ///< channels
  int kernel = 1, stride = 1, groups = 1;  ///< Conv: padding kernel / 2
  bool batch_norm = true;  ///< Conv: followed by batch norm (folded at export); without it a bias
  bool relu = true;        ///< Conv: followed by ReLU
  int scale = 2;           ///< Up: bilinear upsampling factor (half-pixel centres); Pool: the average's
                           ///< kernel and stride
};

/// Channel widths.
struct NetArch {
  int stem = 16, c1 = 24, c2 = 40, c3 = 80;  ///< encoder at 1/2, 1/4, 1/8, 1/16 of the (pooled) input
  int d1 = 48, d2 = 32;                      ///< decoder at 1/8, 1/4 of the (pooled) input
  bool head_block = true;  ///< one more separable block at the last decoder level before the output
  /// Average the input over input_pool x input_pool pixels first (1: none, the shipped model). 2
  /// runs the encoder on a quarter of the pixels: with d0 16 the forward takes 10 against 28 ms at
  /// 640x480, but that network grasped less (docs/benchmarks.md, "GP-net+ on a quarter of the pixels").
  int input_pool = 1;
  /// Channels of one more decoder level at the stem's resolution, with the stem as its skip (0:
  /// none). With input_pool 2 it brings the head back to 1/4 of the image; without it the head is
  /// at 1/8 and the proposer finds a quarter as many peaks.
  int d0 = 0;
  /// Channels of a learned 3x3 stride-2 convolution on the full-resolution input before the stem (0:
  /// none). Like input_pool 2 it runs the encoder on a quarter of the pixels, but on features learned
  /// from every pixel rather than on averages; the two do not combine. With 4 channels, d0 16 and
  /// wider deep stages it grasped more than the shipped model on tables and less on furniture
  /// (docs/benchmarks.md, "A learned input convolution").
  int input_conv = 0;
};

/// The head's stride: the head is at 1/gpnet_output_stride of the input.
int gpnet_output_stride(const NetArch& arch);
/// By how much the input is reduced before the stem: input_pool, or 2 with an input convolution.
int gpnet_input_reduction(const NetArch& arch);
/// The input's sides must be multiples of this: the network reduces the input and then halves four times.
int gpnet_size_multiple(const NetArch& arch);

/// The operations in order: the last is the upsampling of the head (inference::kGpnetHeadChannels
/// at 1/gpnet_output_stride()) to the full size.
std::vector<NetOp> gpnet_ops(const NetArch& arch = {});

}  // namespace graspd::train
