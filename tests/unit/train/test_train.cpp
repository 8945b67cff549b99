// GP-net+'s trainer (train/): it learns, and what it exports is what it trained.

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "gpnet_model.hpp"
#include "graspd/datagen/dataset.hpp"
#include "graspd/inference/gpnet_input.hpp"
#include "graspd/testing/scratch_dir.hpp"
#include "onnx_export.hpp"
#include "training_data.hpp"

namespace graspd::train {
namespace {

/// A tiny dataset: two tabletop scenes of two images each.
std::vector<datagen::ImageRecord> tiny_dataset() {
  const auto dir = testing::scratch_dir();
  datagen::DatasetConfig c;
  c.seed = 5;
  c.domestic_share = 0;
  c.min_objects = c.max_objects = 3;
  c.images_per_scene = 2;
  c.labels.antipodal.max_grasps = 40;
  c.labels.physics_share = 0;
  std::vector<datagen::ImageRecord> images;
  for (int scene = 0; scene < 2; ++scene) {
    EXPECT_TRUE(datagen::generate_scene(c, nullptr, scene, dir.string()));
    for (int i = 0; i < 2; ++i) images.push_back(*datagen::read_image(datagen::scene_dir(dir.string(), scene), i));
  }
  return images;
}

TEST(Training, AFewHundredStepsOnATinyDatasetDriveTheLossWellDown) {
  torch::manual_seed(1);
  torch::set_num_threads(2);
  const auto images = tiny_dataset();
  int positives = 0;
  for (const auto& im : images) positives += static_cast<int>(im.positives.size());
  ASSERT_GT(positives, 20);
  Gpnet net;
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(3e-3));
  std::mt19937_64 rng(3);
  const inference::GpnetInputConfig input;
  const LossConfig loss_config;
  double first = 0, last = 0;
  const int steps = 200, window = 20;
  for (int step = 0; step < steps; ++step) {
    BatchTensors b = to_tensors(make_batch(images, 96, 128, input, 0.08, &rng));
    adam.zero_grad();
    const LossParts l = gpnet_loss(split_head(net->forward(b.input)), b.target, loss_config);
    l.total.backward();
    adam.step();
    if (step < window) first += l.total.item<double>() / window;
    if (step >= steps - window) last += l.total.item<double>() / window;
  }
  EXPECT_LT(last, 0.5 * first) << "first " << first << ", last " << last;

  // It learned the images: on a whole image, positives score higher than negatives.
  torch::NoGradGuard no_grad;
  net->eval();
  BatchTensors whole = to_tensors(make_batch({images[0]}, 480, 640, input, 0.08, nullptr));
  const torch::Tensor quality = torch::sigmoid(split_head(net->forward(whole.input)).quality_logit);
  const torch::Tensor positive = whole.target.label == 2, negative = whole.target.label == 1;
  const double at_positives = quality.masked_select(positive).mean().item<double>();
  const double at_negatives = quality.masked_select(negative).mean().item<double>();
  EXPECT_GT(at_positives, 2 * at_negatives) << at_positives << " vs " << at_negatives;
}

TEST(Training, TheLossLooksAtLabelledPixelsOnly) {
  // One image, 2 x 2 pixels: one positive, one negative, two unlabelled.
  GpnetTargets t;
  t.label = torch::tensor({2.0f, 1.0f, 0.0f, 0.0f}).view({1, 2, 2});
  t.rotation = torch::zeros({1, 4, 2, 2});
  t.rotation.select(1, 0).fill_(1);  // identity
  t.width = torch::full({1, 2, 2}, 0.5f);
  torch::Tensor head = torch::zeros({1, inference::kGpnetHeadChannels, 2, 2});
  head.select(1, 1).fill_(1);  // identity quaternion everywhere
  const LossParts base = gpnet_loss(split_head(head), t, {});
  // Whatever the network says at unlabelled pixels changes nothing.
  torch::Tensor other = head.clone();
  other.index_put_({0, torch::indexing::Slice(), 1, torch::indexing::Slice()}, 7.0f);
  EXPECT_NEAR(gpnet_loss(split_head(other), t, {}).total.item<double>(), base.total.item<double>(), 1e-6);
  // The orientation and width count at the positive only; a sign-flipped quaternion is the same grasp.
  EXPECT_NEAR(base.rotation.item<double>(), 0, 1e-6);
  EXPECT_NEAR(base.width.item<double>(), 0, 1e-6);  // sigmoid(0) = 0.5
  torch::Tensor flipped = head.clone();
  flipped.select(1, 1).fill_(-1);
  EXPECT_NEAR(gpnet_loss(split_head(flipped), t, {}).rotation.item<double>(), 0, 1e-6);
  // Saying "good" at the positive lowers the quality loss.
  torch::Tensor good = head.clone();
  good.index_put_({0, 0, 0, 0}, 5.0f);
  EXPECT_LT(gpnet_loss(split_head(good), t, {}).quality.item<double>(), base.quality.item<double>());
}

TEST(Training, TheRotationLossFitsTheNearestEquallyGoodOrientation) {
  // One positive pixel whose label is the identity; a half turn about the approach (z) is as good.
  GpnetTargets t;
  t.label = torch::tensor({2.0f, 1.0f}).view({1, 1, 2});
  t.rotation = torch::zeros({1, 4, 1, 2});
  t.rotation.select(1, 0).fill_(1);
  t.width = torch::full({1, 1, 2}, 0.5f);
  t.positive_index = torch::tensor({int64_t{0}});
  t.equally_good = torch::tensor({1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f}).view({1, 2, 4});
  // The network says the half turn (w x y z = 0 0 0 1).
  torch::Tensor head = torch::zeros({1, inference::kGpnetHeadChannels, 1, 2});
  head.select(1, 4).fill_(1);
  const GpnetOutputs out = split_head(head);
  LossConfig label, nearest;
  label.rotation_target = RotationTarget::label;
  nearest.rotation_target = RotationTarget::nearest;
  EXPECT_NEAR(gpnet_loss(out, t, nearest).rotation.item<double>(), 0, 1e-6);
  EXPECT_NEAR(gpnet_loss(out, t, label).rotation.item<double>(), 1, 1e-6);  // 1 - |q . q^| = 1
  Metrics m;
  m.add(out, t, 0.08);
  EXPECT_NEAR(m.mean_rotation_error_deg(), 180, 1e-3);
  EXPECT_NEAR(m.mean_nearest_rotation_error_deg(), 0, 0.5);  // float acos near 1
  // Targets without equally good orientations: the label's one, whichever the config asks for.
  GpnetTargets plain = t;
  plain.positive_index = plain.equally_good = torch::Tensor();
  EXPECT_NEAR(gpnet_loss(out, plain, nearest).rotation.item<double>(), 1, 1e-6);
}

TEST(Training, ABatchListsEveryPositiveInItsCropsWithItsEquallyGoodOrientations) {
  const auto images = tiny_dataset();
  std::mt19937_64 rng(4);
  const Batch b = make_batch(images, 96, 128, {}, 0.08, &rng);
  size_t positives = 0;
  for (const float l : b.label) positives += l == 2;
  ASSERT_EQ(b.positive_index.size(), positives);
  ASSERT_EQ(b.equally_good.size(), positives * static_cast<size_t>(b.orientations) * 4);
  const size_t plane = static_cast<size_t>(b.rows) * static_cast<size_t>(b.cols);
  for (size_t k = 0; k < positives; ++k) {
    const auto at = static_cast<size_t>(b.positive_index[k]);
    EXPECT_EQ(b.label[at], 2.0f);
    // The first is the label, the rotation target at that pixel.
    const size_t image = at / plane, pixel = at % plane;
    for (size_t c = 0; c < 4; ++c) {
      EXPECT_FLOAT_EQ(b.equally_good[k * static_cast<size_t>(b.orientations) * 4 + c],
                      b.rotation[(image * 4 + c) * plane + pixel]);
    }
  }
}

TEST(Export, OpenCvDnnComputesWhatLibtorchComputes) {
  torch::manual_seed(2);
  NetArch pooled;  // input pooling and a decoder level at the stem: every kind of op, the head at 1/4
  pooled.input_pool = 2;
  pooled.d0 = 16;
  NetArch learned;  // a learned input convolution in place of the pooling
  learned.input_conv = 4;
  learned.d0 = 16;
  for (const NetArch& arch : {NetArch{}, pooled, learned}) {
    SCOPED_TRACE(arch.input_conv > 0   ? "an input convolution, a decoder level at the stem"
                 : arch.input_pool > 1 ? "input pooling, a decoder level at the stem"
                                       : "the default network");
    Gpnet net(arch);
    ASSERT_EQ(net->output_stride(), 4);
    // A few training-mode passes give the batch norms running statistics of their own.
    for (int i = 0; i < 3; ++i) net->forward(torch::rand({2, 2, 64, 96}));
    net->eval();
    const std::string path = (testing::scratch_dir() / "net.onnx").string();
    ASSERT_TRUE(write_gpnet_onnx(path, fold_for_export(net, {{"graspd.model", "gpnet"}})));
    for (const auto& [rows, cols] : {std::pair{480, 640}, std::pair{96, 128}}) {
      EXPECT_LE(largest_onnx_difference(net, path, torch::rand({1, 2, rows, cols})), 1e-4) << rows << "x" << cols;
    }
  }
}

/// The runtime's reading of an exported head (GpnetHead: the quality upsampled, rotation and width
/// at pixels) against the trainer's full-size outputs.
void expect_graspd_reads_the_head_as_the_trainer(int input_pool, int stem_decoder = 0, int input_conv = 0) {
  torch::manual_seed(3);
  NetArch arch;
  arch.stem = 8;
  arch.head_block = false;
  arch.input_pool = input_pool;
  arch.d0 = stem_decoder;
  arch.input_conv = input_conv;
  Gpnet net(arch);
  for (int i = 0; i < 3; ++i) net->forward(torch::rand({2, 2, 64, 96}));
  net->eval();
  const std::string path = (testing::scratch_dir() / "small.onnx").string();
  ASSERT_TRUE(write_gpnet_onnx(path, fold_for_export(net, {{"graspd.model", "gpnet"}})));
  const int rows = 96, cols = 128, stride = 4 * input_pool * (input_conv > 0 ? 2 : 1) / (stem_decoder > 0 ? 2 : 1);
  ASSERT_EQ(net->output_stride(), stride);
  const torch::Tensor input = torch::rand({1, 2, rows, cols});
  torch::NoGradGuard no_grad;
  const GpnetOutputs full = split_head(net->forward(input));  // what the loss sees, full size
  torch::Tensor head = OnnxGpnet(path, stride).head(input);
  ASSERT_TRUE(head.defined());
  ASSERT_EQ(head.size(2), rows / stride);
  head = head.contiguous();
  const inference::GpnetHead view(head.data_ptr<float>(), rows, cols, stride);

  const cv::Mat1f logits = view.quality_logits();
  ASSERT_EQ(logits.rows, rows);
  ASSERT_EQ(logits.cols, cols);
  const torch::Tensor expected = full.quality_logit[0].contiguous();
  const cv::Mat1f want(rows, cols, expected.data_ptr<float>());
  EXPECT_LE(cv::norm(logits, want, cv::NORM_INF), 1e-4);

  float worst = 0;
  for (int v = 0; v < rows; v += 3) {
    for (int u = 0; u < cols; u += 5) {
      const auto px = view.at(u, v);
      worst = std::max(worst, std::abs(px.quality - torch::sigmoid(full.quality_logit[0][v][u]).item<float>()));
      worst = std::max(worst, std::abs(px.width - full.width[0][v][u].item<float>()));
      for (int i = 0; i < 4; ++i) {
        worst =
            std::max(worst, std::abs(px.rotation[static_cast<size_t>(i)] - full.rotation[0][i][v][u].item<float>()));
      }
    }
  }
  EXPECT_LE(worst, 1e-4);
}

TEST(Export, GraspdReadsTheExportedHeadAsTheTrainerUpsamplesIt) {
  SCOPED_TRACE("no input pooling: the head at 1/4");
  expect_graspd_reads_the_head_as_the_trainer(1);
}

TEST(Export, GraspdReadsAPooledNetworksHeadAsTheTrainerUpsamplesIt) {
  {
    SCOPED_TRACE("2x2 input pooling: the head at 1/8");
    expect_graspd_reads_the_head_as_the_trainer(2);
  }
  {
    SCOPED_TRACE("2x2 input pooling and a decoder level at the stem: the head at 1/4");
    expect_graspd_reads_the_head_as_the_trainer(2, 8);
  }
  {
    SCOPED_TRACE("a learned stride-2 input convolution and a decoder level at the stem: the head at 1/4");
    expect_graspd_reads_the_head_as_the_trainer(1, 8, 4);
  }
}

}  // namespace
}  // namespace graspd::train
