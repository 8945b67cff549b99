#include "gpnet_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/dnn.hpp>

namespace graspd::train {

namespace F = torch::nn::functional;

GpnetImpl::GpnetImpl(const NetArch& arch) : ops_(gpnet_ops(arch)) {
  for (size_t i = 0; i < ops_.size(); ++i) {
    const NetOp& op = ops_[i];
    convs_.emplace_back(nullptr);
    norms_.emplace_back(nullptr);
    if (op.kind != NetOp::Kind::Conv) continue;
    std::string name = op.name;  // libtorch's module names have no dots
    std::replace(name.begin(), name.end(), '.', '_');
    convs_[i] = register_module(name + "_conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(op.in, op.out, op.kernel)
                                                                        .stride(op.stride)
                                                                        .padding(op.kernel / 2)
                                                                        .groups(op.groups)
                                                                        .bias(!op.batch_norm)));
    if (op.batch_norm) norms_[i] = register_module(name + "_bn", torch::nn::BatchNorm2d(op.out));
  }
}

torch::Tensor GpnetImpl::forward(const torch::Tensor& input) {
  std::vector<torch::Tensor> out;
  out.reserve(ops_.size());
  for (size_t i = 0; i < ops_.size(); ++i) {
    const NetOp& op = ops_[i];
    const torch::Tensor& x = op.input < 0 ? input : out[static_cast<size_t>(op.input)];
    switch (op.kind) {
      case NetOp::Kind::Conv: {
        torch::Tensor y = convs_[i]->forward(x);
        if (op.batch_norm) y = norms_[i]->forward(y);
        out.push_back(op.relu ? torch::relu(y) : y);
        break;
      }
      case NetOp::Kind::Up:
        out.push_back(F::interpolate(x, F::InterpolateFuncOptions()
                                            .scale_factor(std::vector<double>{double(op.scale), double(op.scale)})
                                            .mode(torch::kBilinear)
                                            .align_corners(false)));
        break;
      case NetOp::Kind::Concat:
        out.push_back(torch::cat({x, out[static_cast<size_t>(op.skip)]}, 1));
        break;
    }
  }
  return out.back();
}

GpnetOutputs split_head(const torch::Tensor& head) {
  GpnetOutputs o;
  o.quality_logit = head.select(1, 0);
  const torch::Tensor q = head.slice(1, 1, 5);
  o.rotation = q / torch::sqrt((q * q).sum(1, true) + kRotationEpsilon);  // as exported (onnx_export.cpp)
  o.width = torch::sigmoid(head.select(1, 5));
  return o;
}

LossParts gpnet_loss(const GpnetOutputs& out, const GpnetTargets& t, const LossConfig& c) {
  const torch::Tensor positive = t.label == 2, labelled = t.label > 0;
  const torch::Tensor weight = torch::where(positive, torch::full_like(t.label, c.positive_weight),
                                            labelled.to(torch::kFloat));
  const torch::Tensor target = positive.to(torch::kFloat);
  LossParts l;
  const torch::Tensor bce = F::binary_cross_entropy_with_logits(
      out.quality_logit, target, F::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kNone));
  l.quality = (bce * weight).sum() / weight.sum().clamp_min(1);
  const torch::Tensor n_pos = positive.sum().to(torch::kFloat).clamp_min(1);
  const torch::Tensor dot = (out.rotation * t.rotation).sum(1).abs();
  l.rotation = ((1 - dot) * positive).sum() / n_pos;
  l.width = ((out.width - t.width).abs() * positive).sum() / n_pos;
  l.total = l.quality + c.rotation_weight * l.rotation + c.width_weight * l.width;
  return l;
}

void Metrics::add(const GpnetOutputs& out, const GpnetTargets& t, double max_opening) {
  add(out.quality_logit >= 0, out.rotation, out.width, t, max_opening);  // sigmoid >= 0.5
}

void Metrics::add(const torch::Tensor& yes, const torch::Tensor& rotation, const torch::Tensor& width,
                  const GpnetTargets& t, double max_opening) {
  torch::NoGradGuard no_grad;
  const torch::Tensor positive = t.label == 2, negative = t.label == 1;
  positives += static_cast<double>(positive.sum().item<int64_t>());
  negatives += static_cast<double>(negative.sum().item<int64_t>());
  true_positives += static_cast<double>((yes & positive).sum().item<int64_t>());
  true_negatives += static_cast<double>((~yes & negative).sum().item<int64_t>());
  const torch::Tensor dot = (rotation * t.rotation).sum(1).abs().clamp_max(1);
  rotation_error_deg += (2 * torch::acos(dot) * 180 / M_PI * positive).sum().item<double>();
  width_error_m += ((width - t.width).abs() * positive).sum().item<double>() * max_opening;
}

double Metrics::balanced_accuracy() const {
  const double tpr = positives ? true_positives / positives : 0, tnr = negatives ? true_negatives / negatives : 0;
  return (tpr + tnr) / 2;
}

OnnxModel fold_for_export(Gpnet& net, const std::vector<std::pair<std::string, std::string>>& metadata) {
  torch::NoGradGuard no_grad;
  OnnxModel m;
  m.ops = net->ops();
  m.metadata = metadata;
  for (size_t i = 0; i < m.ops.size(); ++i) {
    FoldedConv c;
    if (m.ops[i].kind == NetOp::Kind::Conv) {
      torch::Tensor w = net->conv(i)->weight.detach().clone();
      torch::Tensor b = m.ops[i].batch_norm ? torch::zeros({m.ops[i].out}) : net->conv(i)->bias.detach().clone();
      if (m.ops[i].batch_norm) {
        const auto& bn = net->batch_norm(i);
        const torch::Tensor scale = bn->weight / torch::sqrt(bn->running_var + bn->options.eps());
        w = w * scale.view({-1, 1, 1, 1});
        b = bn->bias - bn->running_mean * scale;
      }
      w = w.contiguous();
      b = b.contiguous();
      c.weight.assign(w.data_ptr<float>(), w.data_ptr<float>() + w.numel());
      c.bias.assign(b.data_ptr<float>(), b.data_ptr<float>() + b.numel());
    }
    m.convs.push_back(std::move(c));
  }
  return m;
}

BatchTensors to_tensors(Batch batch) {
  BatchTensors t{std::move(batch), {}, {}};
  const int64_t n = t.raw.n, r = t.raw.rows, c = t.raw.cols;
  const auto view = [](std::vector<float>& v, std::vector<int64_t> shape) {
    return torch::from_blob(v.data(), shape, torch::kFloat);
  };
  t.input = view(t.raw.input, {n, 2, r, c});
  t.target.label = view(t.raw.label, {n, r, c});
  t.target.rotation = view(t.raw.rotation, {n, 4, r, c});
  t.target.width = view(t.raw.width, {n, r, c});
  return t;
}

struct OnnxGpnet::Net {
  cv::dnn::Net dnn;
};

OnnxGpnet::OnnxGpnet(const std::string& onnx_path) : net_(std::make_unique<Net>()) {
  net_->dnn = cv::dnn::readNetFromONNX(onnx_path);
}
OnnxGpnet::~OnnxGpnet() = default;

OnnxGpnet::Outputs OnnxGpnet::forward(const torch::Tensor& input) {
  const int64_t n = input.size(0), rows = input.size(2), cols = input.size(3);
  torch::Tensor in = input.contiguous();
  const std::vector<int> shape{static_cast<int>(n), 2, static_cast<int>(rows), static_cast<int>(cols)};
  net_->dnn.setInput(cv::Mat(shape, CV_32F, in.data_ptr<float>()).clone(), "input");
  std::vector<cv::Mat> outs;
  net_->dnn.forward(outs, std::vector<cv::String>{"quality", "rotation", "width"});
  const auto tensor = [](cv::Mat& m, std::vector<int64_t> sizes) {
    int64_t count = 1;
    for (int64_t d : sizes) count *= d;
    if (static_cast<int64_t>(m.total()) != count) return torch::Tensor();
    return torch::from_blob(m.ptr<float>(), sizes, torch::kFloat).clone();
  };
  return {tensor(outs[0], {n, rows, cols}), tensor(outs[1], {n, 4, rows, cols}), tensor(outs[2], {n, rows, cols})};
}

double largest_onnx_difference(Gpnet& net, const std::string& onnx_path, const torch::Tensor& input) {
  torch::NoGradGuard no_grad;
  const bool training = net->is_training();
  net->eval();
  const GpnetOutputs t = split_head(net->forward(input));
  net->train(training);
  const OnnxGpnet::Outputs o = OnnxGpnet(onnx_path).forward(input);
  double worst = 0;
  for (const auto& [a, b] : {std::pair{torch::sigmoid(t.quality_logit), o.quality}, std::pair{t.rotation, o.rotation},
                             std::pair{t.width, o.width}}) {
    if (!b.defined()) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, (a - b).abs().max().item<double>());
  }
  return worst;
}

}  // namespace graspd::train
