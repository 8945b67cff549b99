#pragma once
/// @file
/// A GP-net+ model file: what it says about itself (its ONNX metadata, written by graspd-train),
/// the checks that it suits this build and this gripper, and its network loaded in OpenCV DNN. What
/// the daemon checks a model with at start-up, without building a proposer.

#include <map>
#include <optional>
#include <string>

#include <opencv2/dnn.hpp>

#include "graspd/common/config.hpp"
#include "graspd/inference/config.hpp"
#include "graspd/inference/gpnet_input.hpp"

namespace graspd::inference {

/// What a model file says about itself (its ONNX metadata, written by graspd-train).
struct GpnetModelInfo {
  std::string path;
  std::string fingerprint;        ///< FNV-1a of the file (fingerprint.hpp)
  GpnetInputConfig input;         ///< the depth range it was trained on
  double max_opening = 0;         ///< m, the gripper opening its widths are shares of
  double threshold = 0;           ///< the quality threshold chosen on validation data; 0 = none recorded
  int output_stride = kGpnetOutputStride;  ///< the head is at 1/output_stride of the input (4 or 8)
  int size_multiple = kGpnetSizeMultiple;  ///< the input's sides must be multiples of this (16 or 32)
  std::map<std::string, std::string> metadata;  ///< every graspd.* entry
};

/// Reads a model file's metadata and checks that it is a GP-net+ model of graspd's format.
/// @throws ConfigError naming the file and what is wrong (missing, not ONNX, not a graspd model)
GpnetModelInfo read_gpnet_model_info(const std::string& path);

/// The model file an InferenceConfig names: inference.gpnet.model, or the shipped one
/// (models/gpnet.onnx in graspd's data folder, graspd/common/paths.hpp) when that is empty.
std::string gpnet_model_path(const InferenceConfig& inference);

/// The far model an InferenceConfig names (inference.gpnet.far_model; empty with the shipped
/// model: models/gpnet_far.onnx in the data folder), read and checked against the gripper and the
/// model `near`: the same output stride and size multiple, and a depth range reaching farther.
/// None for "none", or empty with a model of one's own.
/// @throws ConfigError naming the file and what is wrong
std::optional<GpnetModelInfo> read_gpnet_far_model_info(const InferenceConfig& inference, const GpnetModelInfo& near,
                                                        const GripperConfig& gripper);

/// Checks that the model was trained for this gripper (its widths are shares of max_opening).
/// @throws ConfigError saying what to retrain
void check_gpnet_gripper(const GpnetModelInfo& info, const GripperConfig& gripper);

/// The model's network in OpenCV DNN (CPU, OpenCV's own backend).
/// @throws ConfigError when OpenCV DNN cannot load it
cv::dnn::Net load_gpnet_net(const GpnetModelInfo& info);

/// "gpnet.onnx fnv1a64:0123456789abcdef": the file's name and fingerprint, as the status shows it.
std::string model_name(const GpnetModelInfo& info);
/// Both, when a far model scores the readings beyond the first's range:
/// "gpnet.onnx fnv1a64:..., beyond 1.50 m gpnet_far.onnx fnv1a64:...".
std::string model_name(const GpnetModelInfo& info, const std::optional<GpnetModelInfo>& far);

/// The model `inference` names checked as the inference worker will load it: its metadata, the
/// gripper, and OpenCV DNN's loading. "name fnv1a64:fingerprint" for a model, "" for a proposer
/// that has none (analytic, random).
/// @throws ConfigError naming the file and what is wrong
std::string check_model(const InferenceConfig& inference, const GripperConfig& gripper);

}  // namespace graspd::inference
