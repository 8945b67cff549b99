#include "gpnet_net.hpp"

#include "graspd/inference/gpnet_input.hpp"

namespace graspd::train {

int gpnet_input_reduction(const NetArch& a) { return a.input_pool * (a.input_conv > 0 ? 2 : 1); }

int gpnet_output_stride(const NetArch& a) {
  return inference::kGpnetOutputStride * gpnet_input_reduction(a) / (a.d0 > 0 ? 2 : 1);
}

int gpnet_size_multiple(const NetArch& a) { return inference::kGpnetSizeMultiple * gpnet_input_reduction(a); }

std::vector<NetOp> gpnet_ops(const NetArch& a) {
  std::vector<NetOp> ops;
  const auto last = [&] { return static_cast<int>(ops.size()) - 1; };
  const auto conv = [&](const std::string& name, int input, int in, int out, int kernel, int stride, int groups) {
    NetOp op;
    op.name = name;
    op.input = input;
    op.in = in;
    op.out = out;
    op.kernel = kernel;
    op.stride = stride;
    op.groups = groups;
    ops.push_back(op);
    return last();
  };
  // Depthwise 3x3 (stride s), then pointwise 1x1: each with batch norm and ReLU.
  const auto separable = [&](const std::string& name, int input, int in, int out, int stride) {
    conv(name + ".dw", input, in, in, 3, stride, in);
    return conv(name + ".pw", last(), in, out, 1, 1, 1);
  };
  const auto up = [&](const std::string& name, int input, int channels, int scale) {
    NetOp op;
    op.kind = NetOp::Kind::Up;
    op.name = name;
    op.input = input;
    op.in = op.out = channels;
    op.scale = scale;
    ops.push_back(op);
    return last();
  };
  const auto concat = [&](const std::string& name, int input, int skip) {
    NetOp op;
    op.kind = NetOp::Kind::Concat;
    op.name = name;
    op.input = input;
    op.skip = skip;
    op.in = op.out = ops[static_cast<size_t>(input)].out + ops[static_cast<size_t>(skip)].out;
    ops.push_back(op);
    return last();
  };

  int x = -1;  // the network's input
  if (a.input_pool > 1) {
    NetOp op;
    op.kind = NetOp::Kind::Pool;
    op.name = "pool";
    op.in = op.out = inference::kGpnetInputChannels;
    op.scale = a.input_pool;
    ops.push_back(op);
    x = last();
  }
  int channels = inference::kGpnetInputChannels;
  if (a.input_conv > 0) {
    x = conv("input_conv", x, channels, a.input_conv, 3, 2, 1);
    channels = a.input_conv;
  }
  // Sizes below are of the reduced input.
  const int stem = conv("stem", x, channels, a.stem, 3, 2, 1);  // 1/2
  x = stem;
  x = separable("enc1a", x, a.stem, a.c1, 2);                                  // 1/4
  const int skip4 = separable("enc1b", x, a.c1, a.c1, 1);
  x = separable("enc2a", skip4, a.c1, a.c2, 2);                                // 1/8
  const int skip8 = separable("enc2b", x, a.c2, a.c2, 1);
  x = separable("enc3a", skip8, a.c2, a.c3, 2);                                // 1/16
  x = separable("enc3b", x, a.c3, a.c3, 1);
  x = separable("enc3c", x, a.c3, a.c3, 1);
  x = up("up8", x, a.c3, 2);                                                   // 1/8
  x = concat("cat8", x, skip8);
  x = separable("dec8", x, a.c3 + a.c2, a.d1, 1);
  x = up("up4", x, a.d1, 2);                                                   // 1/4
  x = concat("cat4", x, skip4);
  x = separable("dec4", x, a.d1 + a.c1, a.d2, 1);
  channels = a.d2;
  if (a.d0 > 0) {  // one more decoder level, at the stem's 1/2
    x = up("up2", x, a.d2, 2);
    x = concat("cat2", x, stem);
    x = separable("dec2", x, a.d2 + a.stem, a.d0, 1);
    channels = a.d0;
  }
  if (a.head_block) x = separable("head", x, channels, channels, 1);
  x = conv("out", x, channels, inference::kGpnetHeadChannels, 1, 1, 1);
  ops[static_cast<size_t>(x)].batch_norm = false;
  ops[static_cast<size_t>(x)].relu = false;
  up("full", x, inference::kGpnetHeadChannels, gpnet_output_stride(a));  // 1/1, training only
  return ops;
}

}  // namespace graspd::train
