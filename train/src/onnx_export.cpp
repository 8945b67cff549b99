#include "onnx_export.hpp"

#include <cstring>
#include <fstream>

#include <onnx/onnx_pb.h>

namespace graspd::train {

namespace {

void add_float_tensor(onnx::GraphProto& graph, const std::string& name, const std::vector<int64_t>& dims,
                      const std::vector<float>& values) {
  onnx::TensorProto* t = graph.add_initializer();
  t->set_name(name);
  t->set_data_type(onnx::TensorProto::FLOAT);
  for (const int64_t d : dims) t->add_dims(d);
  t->set_raw_data(std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float)));
}

onnx::NodeProto* add_node(onnx::GraphProto& graph, const std::string& type, const std::string& name,
                          const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  onnx::NodeProto* n = graph.add_node();
  n->set_op_type(type);
  n->set_name(name);
  for (const auto& i : inputs) n->add_input(i);
  for (const auto& o : outputs) n->add_output(o);
  return n;
}

void add_ints(onnx::NodeProto* n, const std::string& name, const std::vector<int64_t>& values) {
  onnx::AttributeProto* a = n->add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INTS);
  for (const int64_t v : values) a->add_ints(v);
}
void add_int(onnx::NodeProto* n, const std::string& name, int64_t value) {
  onnx::AttributeProto* a = n->add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INT);
  a->set_i(value);
}
void add_string(onnx::NodeProto* n, const std::string& name, const std::string& value) {
  onnx::AttributeProto* a = n->add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::STRING);
  a->set_s(value);
}

/// A value of shape (N, channels, H, W), the sizes symbolic.
void describe(onnx::ValueInfoProto* v, const std::string& name, int channels) {
  v->set_name(name);
  onnx::TypeProto_Tensor* t = v->mutable_type()->mutable_tensor_type();
  t->set_elem_type(onnx::TensorProto::FLOAT);
  onnx::TensorShapeProto* shape = t->mutable_shape();
  shape->add_dim()->set_dim_param("batch");
  shape->add_dim()->set_dim_value(channels);
  shape->add_dim()->set_dim_param("height");
  shape->add_dim()->set_dim_param("width");
}

}  // namespace

tl::expected<void, std::string> write_gpnet_onnx(const std::string& path, const OnnxModel& m) {
  if (m.ops.empty() || m.convs.size() != m.ops.size()) return tl::unexpected(std::string("model: ops and weights differ"));
  onnx::ModelProto model;
  model.set_ir_version(6);
  model.set_producer_name("graspd-train");
  model.set_domain("graspd");
  model.add_opset_import()->set_version(11);
  for (const auto& [key, value] : m.metadata) {
    onnx::StringStringEntryProto* e = model.add_metadata_props();
    e->set_key(key);
    e->set_value(value);
  }
  onnx::GraphProto& g = *model.mutable_graph();
  g.set_name("gpnet");
  describe(g.add_input(), "input", 2);
  add_float_tensor(g, "empty_roi", {0}, {});

  std::vector<std::string> names;  // each op's output
  for (size_t i = 0; i < m.ops.size(); ++i) {
    const NetOp& op = m.ops[i];
    const std::string x = op.input < 0 ? "input" : names[static_cast<size_t>(op.input)];
    const std::string out = op.name;
    switch (op.kind) {
      case NetOp::Kind::Conv: {
        const FoldedConv& w = m.convs[i];
        const auto expected = static_cast<size_t>(op.out) * static_cast<size_t>(op.in / op.groups) *
                              static_cast<size_t>(op.kernel * op.kernel);
        if (w.weight.size() != expected || w.bias.size() != static_cast<size_t>(op.out)) {
          return tl::unexpected("model: the weights of " + op.name + " do not fit its shape");
        }
        add_float_tensor(g, op.name + ".weight", {op.out, op.in / op.groups, op.kernel, op.kernel}, w.weight);
        add_float_tensor(g, op.name + ".bias", {op.out}, w.bias);
        const std::string conv_out = op.relu ? op.name + ".conv" : out;
        onnx::NodeProto* n = add_node(g, "Conv", op.name, {x, op.name + ".weight", op.name + ".bias"}, {conv_out});
        add_ints(n, "kernel_shape", {op.kernel, op.kernel});
        add_ints(n, "strides", {op.stride, op.stride});
        const int64_t p = op.kernel / 2;
        add_ints(n, "pads", {p, p, p, p});
        add_ints(n, "dilations", {1, 1});
        add_int(n, "group", op.groups);
        if (op.relu) add_node(g, "Relu", op.name + ".relu", {conv_out}, {out});
        break;
      }
      case NetOp::Kind::Up: {
        const auto s = static_cast<float>(op.scale);
        add_float_tensor(g, op.name + ".scales", {4}, {1, 1, s, s});
        onnx::NodeProto* n = add_node(g, "Resize", op.name, {x, "empty_roi", op.name + ".scales"}, {out});
        add_string(n, "mode", "linear");
        add_string(n, "coordinate_transformation_mode", "half_pixel");
        break;
      }
      case NetOp::Kind::Concat: {
        onnx::NodeProto* n = add_node(g, "Concat", op.name, {x, names[static_cast<size_t>(op.skip)]}, {out});
        add_int(n, "axis", 1);
        break;
      }
    }
    names.push_back(out);
  }
  if (m.ops.back().out != kHeadChannels) return tl::unexpected(std::string("model: the last op is not the head"));

  // The head: quality and width through a sigmoid, the quaternion normalised.
  onnx::NodeProto* split = add_node(g, "Split", "split", {names.back()}, {"quality_logit", "rotation_raw", "width_logit"});
  add_int(split, "axis", 1);
  add_ints(split, "split", {1, 4, 1});
  add_node(g, "Sigmoid", "quality_sigmoid", {"quality_logit"}, {"quality"});
  add_node(g, "Sigmoid", "width_sigmoid", {"width_logit"}, {"width"});
  // q / sqrt(sum q^2 + eps) from operators OpenCV 4.6 imports well: its ReduceL2 over channels
  // and broadcasting Div do not. A 1x1 convolution of ones sums the squares (its bias the
  // epsilon), another spreads the norm back over four channels.
  add_node(g, "Mul", "rotation_square", {"rotation_raw", "rotation_raw"}, {"rotation_square"});
  add_float_tensor(g, "rotation_sum.weight", {1, 4, 1, 1}, {1, 1, 1, 1});
  add_float_tensor(g, "rotation_sum.bias", {1}, {kRotationEpsilon});
  onnx::NodeProto* sum = add_node(g, "Conv", "rotation_sum", {"rotation_square", "rotation_sum.weight", "rotation_sum.bias"},
                                  {"rotation_sum"});
  add_ints(sum, "kernel_shape", {1, 1});
  add_node(g, "Sqrt", "rotation_norm", {"rotation_sum"}, {"rotation_norm"});
  add_float_tensor(g, "rotation_spread.weight", {4, 1, 1, 1}, {1, 1, 1, 1});
  onnx::NodeProto* spread = add_node(g, "Conv", "rotation_spread", {"rotation_norm", "rotation_spread.weight"},
                                     {"rotation_denominator"});
  add_ints(spread, "kernel_shape", {1, 1});
  add_node(g, "Div", "rotation_unit", {"rotation_raw", "rotation_denominator"}, {"rotation"});
  describe(g.add_output(), "quality", 1);
  describe(g.add_output(), "rotation", 4);
  describe(g.add_output(), "width", 1);

  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out || !model.SerializeToOstream(&out) || !out.flush()) return tl::unexpected("cannot write '" + path + "'");
  return {};
}

}  // namespace graspd::train
