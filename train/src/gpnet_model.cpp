#include "gpnet_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/dnn.hpp>

#include "graspd/inference/gpnet_input.hpp"

namespace graspd::train {

namespace F = torch::nn::functional;

torch::Tensor upsample(const torch::Tensor& x, int scale) {
  return F::interpolate(x, F::InterpolateFuncOptions()
                               .scale_factor(std::vector<double>{double(scale), double(scale)})
                               .mode(torch::kBilinear)
                               .align_corners(false));
}

GpnetImpl::GpnetImpl(const NetArch& arch) : arch_(arch), ops_(gpnet_ops(arch)) {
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

torch::Tensor GpnetImpl::forward(const torch::Tensor& input) { return run(input, ops_.size()); }
torch::Tensor GpnetImpl::head(const torch::Tensor& input) { return run(input, ops_.size() - 1); }

torch::Tensor GpnetImpl::run(const torch::Tensor& input, size_t count) {
  std::vector<torch::Tensor> out;
  out.reserve(count);
  for (size_t i = 0; i < count; ++i) {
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
        out.push_back(upsample(x, op.scale));
        break;
      case NetOp::Kind::Concat:
        out.push_back(torch::cat({x, out[static_cast<size_t>(op.skip)]}, 1));
        break;
      case NetOp::Kind::Pool:
        out.push_back(F::avg_pool2d(x, F::AvgPool2dFuncOptions(op.scale).stride(op.scale)));
        break;
    }
  }
  return out.back();
}

GpnetOutputs split_head(const torch::Tensor& head) {
  GpnetOutputs o;
  o.quality_logit = head.select(1, 0);
  const torch::Tensor q = head.slice(1, 1, 5);
  o.rotation =
      q / torch::sqrt((q * q).sum(1, true) + inference::kGpnetRotationEpsilon);  // as graspd reads it (gpnet_input.hpp)
  o.width = torch::sigmoid(head.select(1, 5));
  return o;
}

namespace {

/// |q . q^| at each positive pixel for the nearest of its equally good orientations: (P).
torch::Tensor nearest_alignment(const torch::Tensor& rotation, const GpnetTargets& t) {
  const torch::Tensor q = rotation.permute({0, 2, 3, 1}).reshape({-1, 4}).index_select(0, t.positive_index);
  return (q.unsqueeze(1) * t.equally_good).sum(2).abs().amax(1);
}

bool has_equally_good(const GpnetTargets& t) { return t.equally_good.defined() && t.equally_good.size(0) > 0; }

}  // namespace

LossParts gpnet_loss(const GpnetOutputs& out, const GpnetTargets& t, const LossConfig& c) {
  const torch::Tensor positive = t.label == 2, labelled = t.label > 0;
  const torch::Tensor weight =
      torch::where(positive, torch::full_like(t.label, c.positive_weight), labelled.to(torch::kFloat));
  const torch::Tensor target = positive.to(torch::kFloat);
  LossParts l;
  const torch::Tensor bce = F::binary_cross_entropy_with_logits(
      out.quality_logit, target, F::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kNone));
  l.quality = (bce * weight).sum() / weight.sum().clamp_min(1);
  const torch::Tensor n_pos = positive.sum().to(torch::kFloat).clamp_min(1);
  if (c.rotation_target == RotationTarget::nearest && has_equally_good(t)) {
    l.rotation = (1 - nearest_alignment(out.rotation, t)).sum() / n_pos;
  } else {
    const torch::Tensor dot = (out.rotation * t.rotation).sum(1).abs();
    l.rotation = ((1 - dot) * positive).sum() / n_pos;
  }
  l.width = ((out.width - t.width).abs() * positive).sum() / n_pos;
  l.total = l.quality + c.rotation_weight * l.rotation + c.width_weight * l.width;
  return l;
}

void Metrics::add(const GpnetOutputs& out, const GpnetTargets& t, double max_opening) {
  torch::NoGradGuard no_grad;
  const torch::Tensor yes = out.quality_logit >= 0;  // sigmoid >= 0.5
  const torch::Tensor& rotation = out.rotation;
  const torch::Tensor& width = out.width;
  const torch::Tensor positive = t.label == 2, negative = t.label == 1;
  positives += static_cast<double>(positive.sum().item<int64_t>());
  negatives += static_cast<double>(negative.sum().item<int64_t>());
  true_positives += static_cast<double>((yes & positive).sum().item<int64_t>());
  true_negatives += static_cast<double>((~yes & negative).sum().item<int64_t>());
  const torch::Tensor dot = (rotation * t.rotation).sum(1).abs().clamp_max(1);
  const double label_error = (2 * torch::acos(dot) * 180 / M_PI * positive).sum().item<double>();
  rotation_error_deg += label_error;
  nearest_rotation_error_deg +=
      has_equally_good(t)
          ? (2 * torch::acos(nearest_alignment(rotation, t).clamp_max(1)) * 180 / M_PI).sum().item<double>()
          : label_error;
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
  const auto p = static_cast<int64_t>(t.raw.positive_index.size());
  if (p > 0) {
    t.target.positive_index = torch::from_blob(t.raw.positive_index.data(), {p}, torch::kInt64);
    t.target.equally_good = view(t.raw.equally_good, {p, t.raw.orientations, 4});
  }
  return t;
}

struct OnnxGpnet::Net {
  cv::dnn::Net dnn;
};

OnnxGpnet::OnnxGpnet(const std::string& onnx_path, int output_stride)
    : net_(std::make_unique<Net>()), stride_(output_stride) {
  net_->dnn = cv::dnn::readNetFromONNX(onnx_path);
}
OnnxGpnet::~OnnxGpnet() = default;

torch::Tensor OnnxGpnet::head(const torch::Tensor& input) {
  const int64_t n = input.size(0), rows = input.size(2), cols = input.size(3);
  torch::Tensor in = input.contiguous();
  const std::vector<int> shape{static_cast<int>(n), 2, static_cast<int>(rows), static_cast<int>(cols)};
  net_->dnn.setInput(cv::Mat(shape, CV_32F, in.data_ptr<float>()).clone(), "input");
  cv::Mat out = net_->dnn.forward("head");
  const int64_t stride = stride_;
  const std::vector<int64_t> sizes{n, inference::kGpnetHeadChannels, rows / stride, cols / stride};
  if (static_cast<int64_t>(out.total()) != n * inference::kGpnetHeadChannels * (rows / stride) * (cols / stride)) {
    return {};
  }
  return torch::from_blob(out.ptr<float>(), sizes, torch::kFloat).clone();
}

double largest_onnx_difference(Gpnet& net, const std::string& onnx_path, const torch::Tensor& input,
                               std::array<double, 3>* per_output) {
  torch::NoGradGuard no_grad;
  const bool training = net->is_training();
  net->eval();
  const torch::Tensor expected = net->head(input);
  net->train(training);
  const int stride = net->output_stride();
  const torch::Tensor got = OnnxGpnet(onnx_path, stride).head(input);
  if (!got.defined() || got.sizes() != expected.sizes()) return std::numeric_limits<double>::infinity();
  // Compared as graspd reads them: a trained head's logits reach tens, where float rounding alone
  // differs by 1e-4 without changing a confidence. The quaternion before its normalisation: that
  // divides a difference by |q|, which the network leaves small where it sees no grasp (1.9e-4
  // there on a trained model whose raw channels agree to 2.7e-5). Where |q| exceeds 1 the
  // difference is taken relative to it, as float rounding is: a model trained to 6000 steps on
  // 1,200 scenes has |q| up to tens and differs by 1.4e-4 there, a change of 1e-5 in its grasp.
  const auto read = [stride](const torch::Tensor& head) { return split_head(upsample(head, stride)); };
  const GpnetOutputs a = read(expected), b = read(got);
  const torch::Tensor length = upsample(expected, stride).slice(1, 1, 5).norm(2, 1, true).clamp_min(1);
  const auto quaternion = [&](const torch::Tensor& head) { return upsample(head, stride).slice(1, 1, 5) / length; };
  double worst = 0;
  size_t k = 0;
  for (const auto& [x, y] : {std::pair{torch::sigmoid(a.quality_logit), torch::sigmoid(b.quality_logit)},
                             std::pair{quaternion(expected), quaternion(got)}, std::pair{a.width, b.width}}) {
    const double d = (x - y).abs().max().item<double>();
    if (per_output) (*per_output)[k] = d;
    ++k;
    worst = std::max(worst, d);
  }
  return worst;
}

}  // namespace graspd::train
