#include "graspd/inference/gpnet_model.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <onnx/onnx_pb.h>

#include "graspd/common/fingerprint.hpp"
#include "graspd/common/paths.hpp"

namespace graspd::inference {

namespace {

double metadata_number(const GpnetModelInfo& info, const std::string& key) {
  const auto it = info.metadata.find(key);
  if (it == info.metadata.end()) throw ConfigError("model '" + info.path + "' has no " + key + " in its metadata");
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    throw ConfigError("model '" + info.path + "': " + key + " is not a number ('" + it->second + "')");
  }
}

}  // namespace

GpnetModelInfo read_gpnet_model_info(const std::string& path) {
  GpnetModelInfo info;
  info.path = path;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("inference.gpnet.model: cannot read '" + path + "'");
  onnx::ModelProto model;
  if (!model.ParseFromIstream(&in) || !model.has_graph()) {
    throw ConfigError("inference.gpnet.model: '" + path + "' is not an ONNX model (corrupt or another format)");
  }
  for (const auto& entry : model.metadata_props()) {
    if (entry.key().rfind("graspd.", 0) == 0) info.metadata[entry.key()] = entry.value();
  }
  const auto kind = info.metadata.find("graspd.model");
  if (kind == info.metadata.end() || kind->second != "gpnet") {
    throw ConfigError("inference.gpnet.model: '" + path +
                      "' is an ONNX model but not one of graspd-train's GP-net+ models");
  }
  const auto v = info.metadata.find("graspd.format_version");
  const std::string version = v == info.metadata.end() ? std::string("none") : v->second;
  if (version != "2" && version != std::to_string(kGpnetFormatVersion)) {
    throw ConfigError("inference.gpnet.model: '" + path + "' has format version " + version +
                      ", this build reads 2 and " + std::to_string(kGpnetFormatVersion) +
                      (version == "1" ? " (version 1 ends at full size): re-export its run with "
                                        "'graspd-train export --run RUN --out FILE'"
                                      : ""));
  }
  if (version != "2") {  // format 2 models have their head at 1/4 and take multiples of 16
    const double stride = metadata_number(info, "graspd.output_stride");
    if (stride != 4 && stride != 8) {
      throw ConfigError("inference.gpnet.model: '" + path + "' has its head at 1/" +
                        info.metadata["graspd.output_stride"] + " of the input; this build reads 1/4 and 1/8");
    }
    const double multiple = metadata_number(info, "graspd.size_multiple");
    if (multiple != 16 && multiple != 32) {
      throw ConfigError("inference.gpnet.model: '" + path + "' takes image sides in multiples of " +
                        info.metadata["graspd.size_multiple"] + "; this build pads to multiples of 16 and 32");
    }
    info.output_stride = static_cast<int>(stride);
    info.size_multiple = static_cast<int>(multiple);
  }
  info.input.min_depth = metadata_number(info, "graspd.min_depth");
  info.input.max_depth = metadata_number(info, "graspd.max_depth");
  info.max_opening = metadata_number(info, "graspd.max_opening");
  if (info.metadata.count("graspd.threshold")) info.threshold = metadata_number(info, "graspd.threshold");
  info.fingerprint = file_fingerprint(path).value_or("");
  return info;
}

std::string gpnet_model_path(const InferenceConfig& inference) {
  return inference.gpnet.model.empty() ? data_path("models/gpnet.onnx") : inference.gpnet.model;
}

void check_gpnet_gripper(const GpnetModelInfo& info, const GripperConfig& gripper) {
  if (std::abs(info.max_opening - gripper.max_opening) > 1e-6) {
    throw ConfigError("inference.gpnet.model: '" + info.path + "' was trained for a gripper opening of " +
                      std::to_string(info.max_opening) + " m, gripper.max_opening is " +
                      std::to_string(gripper.max_opening) + " m: retrain it for this gripper (README)");
  }
}

cv::dnn::Net load_gpnet_net(const GpnetModelInfo& info) {
  cv::dnn::Net net;
  try {
    net = cv::dnn::readNetFromONNX(info.path);
  } catch (const cv::Exception& e) {
    throw ConfigError("inference.gpnet.model: OpenCV DNN cannot load '" + info.path + "': " + e.what());
  }
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  return net;
}

std::string model_name(const GpnetModelInfo& info) {
  return std::filesystem::path(info.path).filename().string() + " fnv1a64:" + info.fingerprint;
}

std::optional<GpnetModelInfo> read_gpnet_far_model_info(const InferenceConfig& inference, const GpnetModelInfo& near,
                                                        const GripperConfig& gripper) {
  const std::string& name = inference.gpnet.far_model;
  if (!inference.gpnet.uses_far_model()) return std::nullopt;
  GpnetModelInfo far = read_gpnet_model_info(name.empty() ? data_path("models/gpnet_far.onnx") : name);
  check_gpnet_gripper(far, gripper);
  if (far.output_stride != near.output_stride || far.size_multiple != near.size_multiple) {
    throw ConfigError("inference.gpnet.far_model: '" + far.path + "' has its head at 1/" +
                      std::to_string(far.output_stride) + " and sides in multiples of " +
                      std::to_string(far.size_multiple) + "; the model's are 1/" + std::to_string(near.output_stride) +
                      " and " + std::to_string(near.size_multiple));
  }
  if (far.input.max_depth <= near.input.max_depth) {
    throw ConfigError("inference.gpnet.far_model: '" + far.path + "' reads depth to " +
                      std::to_string(far.input.max_depth) + " m, no farther than the model's " +
                      std::to_string(near.input.max_depth) + " m");
  }
  return far;
}

std::string model_name(const GpnetModelInfo& info, const std::optional<GpnetModelInfo>& far) {
  if (!far) return model_name(info);
  char range[32];
  std::snprintf(range, sizeof range, "%.2f", info.input.max_depth);
  return model_name(info) + ", beyond " + range + " m " + model_name(*far);
}

std::string check_model(const InferenceConfig& inference, const GripperConfig& gripper) {
  if (inference.proposer != "gpnet") return "";
  const GpnetModelInfo info = read_gpnet_model_info(gpnet_model_path(inference));
  check_gpnet_gripper(info, gripper);
  load_gpnet_net(info);
  const auto far = read_gpnet_far_model_info(inference, info, gripper);
  if (far) load_gpnet_net(*far);
  return model_name(info, far);
}

}  // namespace graspd::inference
