#include "onnx_export.hpp"

#include <cstring>
#include <fstream>

#include <onnx/onnx_pb.h>

#include "graspd/inference/gpnet_input.hpp"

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

  // Everything but the trailing upsampling, which only the training's loss needs.
  const NetOp& last = m.ops.back();
  if (last.kind != NetOp::Kind::Up || last.out != inference::kGpnetHeadChannels ||
      last.input != static_cast<int>(m.ops.size()) - 2) {
    return tl::unexpected(std::string("model: the last op is not the head's upsampling"));
  }
  const size_t exported = m.ops.size() - 1;
  std::vector<std::string> names;  // each op's output
  for (size_t i = 0; i < exported; ++i) {
    const NetOp& op = m.ops[i];
    const std::string x = op.input < 0 ? "input" : names[static_cast<size_t>(op.input)];
    const std::string out = i + 1 == exported ? std::string("head") : op.name;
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
      case NetOp::Kind::Pool: {
        onnx::NodeProto* n = add_node(g, "AveragePool", op.name, {x}, {out});
        add_ints(n, "kernel_shape", {op.scale, op.scale});
        add_ints(n, "strides", {op.scale, op.scale});
        break;
      }
    }
    names.push_back(out);
  }
  describe(g.add_output(), "head", inference::kGpnetHeadChannels);

  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out || !model.SerializeToOstream(&out) || !out.flush()) return tl::unexpected("cannot write '" + path + "'");
  return {};
}

}  // namespace graspd::train
