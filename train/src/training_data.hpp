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

/// The images of a dataset's finished scenes; every validation_every-th scene (index % n == n - 1)
/// validates, so the two never share a scene. An error when the dataset is unreadable or empty.
tl::expected<TrainingSplit, std::string> split_dataset(const std::string& dir, int validation_every);

/// One batch: n crops of rows x cols, channel first.
struct Batch {
  int n = 0, rows = 0, cols = 0;
  std::vector<float> input;     ///< n x 2 x rows x cols (gpnet_input.hpp)
  std::vector<float> label;     ///< n x rows x cols: 0 unlabelled, 1 negative, 2 positive
  std::vector<float> rotation;  ///< n x 4 x rows x cols: quaternion w, x, y, z at positives
  std::vector<float> width;     ///< n x rows x cols: width / max_opening at positives
};

/// A batch of `images` cropped to rows x cols: at random offsets from `rng`, or centred when rng is
/// null. rows and cols must be multiples of 16 and fit the images.
Batch make_batch(const std::vector<datagen::ImageRecord>& images, int rows, int cols,
                 const inference::GpnetInputConfig& input, double max_opening, std::mt19937_64* rng);

}  // namespace graspd::train
