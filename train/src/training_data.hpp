#pragma once
/// @file
/// The trainer's view of a dataset (docs/dataset.md): which images train and which validate, and
/// batches of crops as flat float arrays for libtorch to wrap. No libtorch here.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "graspd/datagen/dataset_format.hpp"
#include "graspd/inference/gpnet_input.hpp"

namespace graspd::train {

struct ImageRef {
  std::string folder;  ///< the scene's folder
  int scene = 0, image = 0;
};

struct TrainingSplit {
  datagen::Manifest manifest;
  std::vector<ImageRef> train, validation;
};

/// The images of the finished scenes of one or more datasets (chunks made with different seeds);
/// every validation_every-th scene of each (index % n == n - 1) validates, so the two never share
/// a scene. The manifest is the first dataset's; the others must agree with it on what the
/// network learns for (depth range, gripper, camera). An error when a dataset is unreadable, they
/// disagree, or there is nothing to train on.
tl::expected<TrainingSplit, std::string> split_dataset(const std::vector<std::string>& dirs, int validation_every);

/// One batch: n crops of rows x cols, channel first.
struct Batch {
  int n = 0, rows = 0, cols = 0;
  std::vector<float> input;     ///< n x 2 x rows x cols (gpnet_input.hpp)
  std::vector<float> label;     ///< n x rows x cols: 0 unlabelled, 1 negative, 2 positive
  std::vector<float> rotation;  ///< n x 4 x rows x cols: quaternion w, x, y, z at positives
  std::vector<float> width;     ///< n x rows x cols: width / max_opening at positives
  /// Per positive pixel in the crops: its index in n x rows x cols, and `orientations` x 4 floats,
  /// its equally good orientations (datagen::equally_good_orientations, the label first), the
  /// last repeated where it has fewer.
  std::vector<int64_t> positive_index;
  std::vector<float> equally_good;
  int orientations = 0;
};

/// A batch of `images` cropped to rows x cols: at random offsets from `rng`, or centred when rng is
/// null. rows and cols must be multiples of 16 and fit the images.
Batch make_batch(const std::vector<datagen::ImageRecord>& images, int rows, int cols,
                 const inference::GpnetInputConfig& input, double max_opening, std::mt19937_64* rng);

}  // namespace graspd::train
