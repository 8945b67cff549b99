// The GP-net+ proposer (inference/gpnet_proposer.hpp): model files are checked before use, and a
// network's maps become grasps in graspd's convention. The models here are graspd-train's ONNX
// writer with random weights: what matters is the file and the decoding, not what was learned.

#include "graspd/inference/gpnet_proposer.hpp"

#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <onnx/onnx_pb.h>

#include "graspd/testing/scenes.hpp"
#include "graspd/testing/scratch_dir.hpp"
#include "onnx_export.hpp"

namespace graspd::inference {
namespace {

/// A GP-net+ model file with random weights and the metadata graspd-train writes: format 3 with its
/// input pooled and a decoder level at the stem (the head at 1/4; without that level, stem_decoder
/// 0, at 1/8), or format 2 (the shipped network's ops: no pooling, the head at 1/4).
std::string random_model(const std::filesystem::path& dir, double max_opening, bool graspd_metadata = true,
                         int format_version = kGpnetFormatVersion, int stem_decoder = 16, double max_depth = 1.5) {
  train::OnnxModel m;
  train::NetArch arch;
  arch.input_pool = 2;
  arch.d0 = stem_decoder;
  if (format_version < 3) {
    arch.input_pool = 1;
    arch.d0 = 0;
  }
  m.ops = train::gpnet_ops(arch);
  std::mt19937_64 rng(4);
  std::normal_distribution<float> n(0.0f, 0.3f);
  for (const auto& op : m.ops) {
    train::FoldedConv c;
    if (op.kind == train::NetOp::Kind::Conv) {
      c.weight.resize(static_cast<size_t>(op.out * (op.in / op.groups) * op.kernel * op.kernel));
      for (float& w : c.weight) w = n(rng);
      c.bias.resize(static_cast<size_t>(op.out));
      for (float& b : c.bias) b = n(rng);
    }
    m.convs.push_back(c);
  }
  if (graspd_metadata) {
    m.metadata = {{"graspd.model", "gpnet"},
                  {"graspd.format_version", std::to_string(format_version)},
                  {"graspd.min_depth", "0.2"},
                  {"graspd.max_depth", std::to_string(max_depth)},
                  {"graspd.max_opening", std::to_string(max_opening)},
                  {"graspd.threshold", "0.4"}};
    if (format_version >= 3) {
      m.metadata.emplace_back("graspd.output_stride", std::to_string(m.ops.back().scale));
      m.metadata.emplace_back("graspd.size_multiple", std::to_string(train::gpnet_size_multiple(arch)));
    }
  }
  const std::string path = (dir / ("model_" + std::to_string(max_opening) + (graspd_metadata ? "" : "_bare") + "_v" +
                                   std::to_string(format_version) + "_d" + std::to_string(arch.d0) + "_z" +
                                   std::to_string(max_depth) + ".onnx"))
                               .string();
  EXPECT_TRUE(train::write_gpnet_onnx(path, m));
  return path;
}

/// The ConfigError message GpnetProposer throws for this configuration ("" when none).
std::string refusal_of(const InferenceConfig& c, const GripperConfig& gripper = {}) {
  try {
    make_proposer(c, gripper);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// ... for this model file.
std::string refusal(const std::string& model, const GripperConfig& gripper = {}) {
  InferenceConfig c;
  c.proposer = "gpnet";
  c.gpnet.model = model;
  return refusal_of(c, gripper);
}

TEST(GpnetModel, MissingCorruptForeignAndMismatchedModelsAreRefusedWithAReason) {
  const auto dir = testing::scratch_dir();
  EXPECT_NE(refusal((dir / "none.onnx").string()).find("cannot read"), std::string::npos);
  std::ofstream(dir / "garbage.onnx") << "this is not a protobuf \x01\x02\x03 at all";
  EXPECT_NE(refusal((dir / "garbage.onnx").string()).find("not an ONNX model"), std::string::npos)
      << refusal((dir / "garbage.onnx").string());
  EXPECT_NE(refusal(random_model(dir, 0.08, false)).find("not one of graspd-train's"), std::string::npos);
  const std::string wide = refusal(random_model(dir, 0.1));
  EXPECT_NE(wide.find("gripper opening of 0.1"), std::string::npos) << wide;
  // A model of the first format (full-size outputs) is refused with what to do about it.
  const std::string old = refusal(random_model(dir, 0.08, true, 1));
  EXPECT_NE(old.find("format version 1"), std::string::npos) << old;
  EXPECT_NE(old.find("graspd-train export"), std::string::npos) << old;
  EXPECT_EQ(refusal(random_model(dir, 0.08)), "");
}

TEST(GpnetModel, TheModelsMetadataIsReadAndTheStatusNamesTheFile) {
  const auto path = random_model(testing::scratch_dir(), 0.08);
  const GpnetModelInfo info = read_gpnet_model_info(path);
  EXPECT_DOUBLE_EQ(info.input.min_depth, 0.2);
  EXPECT_DOUBLE_EQ(info.input.max_depth, 1.5);
  EXPECT_DOUBLE_EQ(info.threshold, 0.4);
  EXPECT_EQ(info.fingerprint.size(), 16u);
  InferenceConfig c;
  c.gpnet.model = path;
  const GpnetProposer p(c, {});
  EXPECT_DOUBLE_EQ(p.threshold(), 0.4);  // the model's, the configuration leaving it at 0
  EXPECT_EQ(p.model(), std::filesystem::path(path).filename().string() + " fnv1a64:" + info.fingerprint);
  c.gpnet.threshold = 0.7;
  EXPECT_DOUBLE_EQ(GpnetProposer(c, {}).threshold(), 0.7);
}

/// The proposer's grasps on the box scene from a random model of this format, its head at
/// 1/stride of the frame.
void expect_maps_become_grasps(int format_version, int stem_decoder, int stride) {
  InferenceConfig c;
  c.gpnet.model = random_model(testing::scratch_dir(), 0.08, true, format_version, stem_decoder);
  c.gpnet.threshold = 0.05;
  GpnetProposer p(c, {});
  EXPECT_EQ(p.info().output_stride, stride);
  testing::Rendering r;
  testing::make_request(testing::named_scene("box"), testing::View{}, &r);
  DepthInput in{r.depth.clone(), testing::thesis_camera(), {}};
  const auto grasps = p.propose(in);
  ASSERT_FALSE(grasps.empty());
  EXPECT_LE(static_cast<int>(grasps.size()), c.nms.max_proposals);
  for (size_t i = 0; i < grasps.size(); ++i) {
    const GraspProposal& g = grasps[i];
    if (i > 0) {
      EXPECT_LE(g.confidence, grasps[i - 1].confidence);
    }
    EXPECT_GE(g.confidence, 0.05);
    const float z = in.depth(g.v, g.u);
    ASSERT_TRUE(z >= 0.2f && z <= 1.5f) << z;
    EXPECT_LT((g.contact_camera - in.camera.deproject(g.u, g.v, z)).norm(), 1e-9);
    const Eigen::Matrix3d R = g.T_camera_grasp.linear();
    EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0, 1e-9);
    EXPECT_GE(g.width, 0);
    EXPECT_LE(g.width, 0.08);
    EXPECT_LT((g.T_camera_grasp.translation() - (g.contact_camera + 0.5 * g.width * R.col(0))).norm(), 1e-9);
    for (size_t j = 0; j < i; ++j) {
      EXPECT_GE(std::hypot(g.u - grasps[j].u, g.v - grasps[j].v), c.nms.min_distance_px);
    }
  }
  // A target region: every contact inside it.
  in.target = cv::Mat1b(in.depth.size(), uint8_t(0));
  in.target(cv::Rect(200, 150, 200, 150)).setTo(1);
  for (const auto& g : p.propose(in)) EXPECT_TRUE(cv::Rect(200, 150, 200, 150).contains({g.u, g.v}));
  // Images whose size is not a multiple of the network's (16, or 32 with input pooling) are padded,
  // not refused; 464 rows are a multiple of 16 but not of 32.
  for (const cv::Size size : {cv::Size(630, 470), cv::Size(640, 464)}) {
    DepthInput odd{r.depth(cv::Rect(cv::Point(0, 0), size)).clone(), testing::thesis_camera(), {}};
    for (const auto& g : p.propose(odd)) EXPECT_TRUE(g.u < size.width && g.v < size.height);
  }
}

TEST(GpnetProposer, ReadingsBeyondTheModelsRangeAreTheFarModels) {
  const auto dir = testing::scratch_dir();
  InferenceConfig c;
  c.gpnet.model = random_model(dir, 0.08);
  c.gpnet.threshold = 0.05;
  testing::Rendering r;
  testing::make_request(testing::named_scene("box"), testing::View{}, &r);
  // The box scene moved back: every reading from 1.6 m on, beyond the model's 1.5 m (the far
  // model's 2 m take the box and the table around it).
  cv::Mat1f far = r.depth.clone();
  double lo = 0;
  cv::minMaxLoc(far, &lo, nullptr, nullptr, nullptr, far == far);
  far = far - lo + 1.6;
  const DepthInput in{far, testing::thesis_camera(), {}};
  EXPECT_TRUE(GpnetProposer(c, {}).propose(in).empty()) << "the model reads nothing there";

  c.gpnet.far_model = random_model(dir, 0.08, true, kGpnetFormatVersion, 16, 2.0);
  GpnetProposer both(c, {});
  const auto grasps = both.propose(in);
  ASSERT_FALSE(grasps.empty());
  for (const auto& g : grasps) EXPECT_GT(in.depth(g.v, g.u), 1.5f);
  EXPECT_NE(both.model().find(", beyond 1.50 m model_"), std::string::npos) << both.model();
  // Nearer readings stay the model's: on the frame itself the two give the same grasps.
  const DepthInput near{r.depth.clone(), testing::thesis_camera(), {}};
  c.gpnet.far_model = "none";
  const auto own = GpnetProposer(c, {}).propose(near);
  const auto with_far = both.propose(near);
  ASSERT_EQ(own.size(), with_far.size());
  for (size_t i = 0; i < own.size(); ++i) {
    EXPECT_EQ(own[i].u, with_far[i].u);
    EXPECT_EQ(own[i].v, with_far[i].v);
    EXPECT_FLOAT_EQ(static_cast<float>(own[i].confidence), static_cast<float>(with_far[i].confidence));
  }
  // A far model that reads no farther, or with another head, is refused with a reason.
  c.gpnet.far_model = random_model(dir, 0.08, true, kGpnetFormatVersion, 16, 1.5);
  EXPECT_NE(refusal_of(c).find("no farther than the model's"), std::string::npos) << refusal_of(c);
  c.gpnet.far_model = random_model(dir, 0.08, true, kGpnetFormatVersion, 0, 2.0);
  EXPECT_NE(refusal_of(c).find("has its head at 1/8"), std::string::npos) << refusal_of(c);
}

TEST(GpnetProposer, AnOrientationWhoseOtherContactIsNearerTheCameraIsReadTurnedAboutItsApproach) {
  const Eigen::Vector3d contact(0.1, 0.0, 0.6);
  const double width = 0.05;
  // x away from the camera (the other contact behind): as the network said.
  const Eigen::Quaterniond away(Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(gpnet_grasp_rotation(away, contact, width).isApprox(away.toRotationMatrix()));
  // The same grasp turned 180 deg about its approach: x back toward the camera. Read as the first.
  const Eigen::Quaterniond toward = away * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  const Eigen::Matrix3d R = gpnet_grasp_rotation(toward, contact, width);
  EXPECT_TRUE(R.isApprox(away.toRotationMatrix(), 1e-9)) << R;
  EXPECT_NEAR(R.determinant(), 1, 1e-9);
  EXPECT_GE((contact + width * R.col(0)).norm(), contact.norm());
}

TEST(GpnetProposer, MapsBecomeGraspsAtValidPixelsInsideTheTargetAndApart) { expect_maps_become_grasps(3, 16, 4); }

TEST(GpnetProposer, AHeadAtAnEighthOfTheFrameIsReadAtItsStride) { expect_maps_become_grasps(3, 0, 8); }

TEST(GpnetProposer, AFormatTwoModelIsReadWithItsHeadAtAQuarterOfTheFrame) { expect_maps_become_grasps(2, 0, 4); }

TEST(GpnetModel, AFormatThreeModelWithoutOrWithAnUnknownStrideOrSizeMultipleIsRefused) {
  const auto dir = testing::scratch_dir();
  const std::string path = random_model(dir, 0.08);
  onnx::ModelProto model;
  {
    std::ifstream in(path, std::ios::binary);
    ASSERT_TRUE(model.ParseFromIstream(&in));
  }
  // The model with its entry `key` set to `value` ("": removed), written to `to`.
  const auto rewrite = [&](const std::string& key, const std::string& value, const std::string& to) {
    onnx::ModelProto m = model;
    auto* props = m.mutable_metadata_props();
    for (int i = props->size() - 1; i >= 0; --i) {
      if (props->Get(i).key() == key) props->DeleteSubrange(i, 1);
    }
    if (!value.empty()) {
      auto* e = m.add_metadata_props();
      e->set_key(key);
      e->set_value(value);
    }
    std::ofstream out(to, std::ios::binary | std::ios::trunc);
    EXPECT_TRUE(m.SerializeToOstream(&out));
    return to;
  };
  const std::string none = refusal(rewrite("graspd.output_stride", "", (dir / "no_stride.onnx").string()));
  EXPECT_NE(none.find("no graspd.output_stride"), std::string::npos) << none;
  const std::string odd = refusal(rewrite("graspd.output_stride", "16", (dir / "stride16.onnx").string()));
  EXPECT_NE(odd.find("1/16"), std::string::npos) << odd;
  EXPECT_EQ(refusal(rewrite("graspd.output_stride", "8", (dir / "stride8.onnx").string())), "");
  const std::string sizes = refusal(rewrite("graspd.size_multiple", "", (dir / "no_multiple.onnx").string()));
  EXPECT_NE(sizes.find("no graspd.size_multiple"), std::string::npos) << sizes;
  const std::string odd_sizes = refusal(rewrite("graspd.size_multiple", "24", (dir / "multiple24.onnx").string()));
  EXPECT_NE(odd_sizes.find("multiples of 24"), std::string::npos) << odd_sizes;
}

}  // namespace
}  // namespace graspd::inference
