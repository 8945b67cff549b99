#include "training_data.hpp"

#include <algorithm>
#include <stdexcept>

namespace graspd::train {

tl::expected<TrainingSplit, std::string> split_dataset(const std::vector<std::string>& dirs, int validation_every) {
  if (dirs.empty()) return tl::unexpected(std::string("no dataset given"));
  TrainingSplit split;
  for (size_t d = 0; d < dirs.size(); ++d) {
    const std::string& dir = dirs[d];
    auto manifest = datagen::read_manifest(dir);
    if (!manifest) return tl::unexpected(manifest.error());
    if (d == 0) {
      split.manifest = *manifest;
    } else {
      for (const char* key : {"/image/min_depth", "/image/max_depth", "/gripper/max_opening", "/labels/rotations"}) {
        const nlohmann::json::json_pointer at(key);
        if (manifest->generator.value(at, nlohmann::json()) != split.manifest.generator.value(at, nlohmann::json())) {
          return tl::unexpected("'" + dir + "' differs from '" + dirs.front() + "' in " + key +
                                ": the chunks of one training must agree on what the network learns for");
        }
      }
      const PinholeCamera &a = manifest->camera, &b = split.manifest.camera;
      if (a.width != b.width || a.height != b.height || a.fx != b.fx || a.fy != b.fy || a.cx != b.cx || a.cy != b.cy) {
        return tl::unexpected("'" + dir + "' has another camera than '" + dirs.front() + "'");
      }
    }
    for (int s = 0; s < manifest->scenes; ++s) {
      const std::string folder = datagen::scene_dir(dir, s);
      auto scene = datagen::read_scene_json(folder);
      if (!scene) return tl::unexpected(scene.error());
      if (!*scene) continue;  // unfinished
      const int images = (**scene).at("images").get<int>();
      auto& to = validation_every > 1 && s % validation_every == validation_every - 1 ? split.validation : split.train;
      for (int i = 0; i < images; ++i) to.push_back({folder, s, i});
    }
  }
  if (split.train.empty()) return tl::unexpected("'" + dirs.front() + "' has no finished scene to train on");
  return split;
}

Batch make_batch(const std::vector<datagen::ImageRecord>& images, int rows, int cols,
                 const inference::GpnetInputConfig& input, double max_opening, std::mt19937_64* rng) {
  if (rows % inference::kGpnetSizeMultiple || cols % inference::kGpnetSizeMultiple) {
    throw std::invalid_argument("crop sizes must be multiples of 16");
  }
  Batch b;
  b.n = static_cast<int>(images.size());
  b.rows = rows;
  b.cols = cols;
  const size_t plane = static_cast<size_t>(rows) * static_cast<size_t>(cols);
  b.input.assign(2 * plane * images.size(), 0.0f);
  b.label.assign(plane * images.size(), 0.0f);
  b.rotation.assign(4 * plane * images.size(), 0.0f);
  b.width.assign(plane * images.size(), 0.0f);
  std::vector<std::vector<Eigen::Quaternionf>> good;
  for (size_t k = 0; k < images.size(); ++k) {
    const datagen::ImageRecord& im = images[k];
    if (im.depth.rows < rows || im.depth.cols < cols) throw std::invalid_argument("crop larger than the image");
    int v0 = (im.depth.rows - rows) / 2, u0 = (im.depth.cols - cols) / 2;
    if (rng) {
      v0 = std::uniform_int_distribution<int>(0, im.depth.rows - rows)(*rng);
      u0 = std::uniform_int_distribution<int>(0, im.depth.cols - cols)(*rng);
    }
    const cv::Rect roi(u0, v0, cols, rows);
    inference::prepare_gpnet_input(im.depth(roi).clone(), input, b.input.data() + 2 * plane * k);
    const cv::Mat1b label = im.label(roi);
    float* l = b.label.data() + plane * k;
    for (int v = 0; v < rows; ++v)
      for (int u = 0; u < cols; ++u) l[static_cast<size_t>(v * cols + u)] = label(v, u);
    float* q = b.rotation.data() + 4 * plane * k;
    float* w = b.width.data() + plane * k;
    for (const datagen::PositivePixel& p : im.positives) {
      const int u = static_cast<int>(p.u) - u0, v = static_cast<int>(p.v) - v0;
      if (u < 0 || v < 0 || u >= cols || v >= rows) continue;
      const size_t at = static_cast<size_t>(v * cols + u);
      q[at] = p.qw;
      q[plane + at] = p.qx;
      q[2 * plane + at] = p.qy;
      q[3 * plane + at] = p.qz;
      w[at] = static_cast<float>(p.width / max_opening);
      b.positive_index.push_back(static_cast<int64_t>(plane * k + at));
      good.push_back(datagen::equally_good_orientations(p));
      b.orientations = std::max(b.orientations, static_cast<int>(good.back().size()));
    }
  }
  b.equally_good.reserve(good.size() * static_cast<size_t>(b.orientations) * 4);
  for (const auto& set : good) {
    for (int j = 0; j < b.orientations; ++j) {
      const Eigen::Quaternionf& q = set[std::min(static_cast<size_t>(j), set.size() - 1)];
      b.equally_good.insert(b.equally_good.end(), {q.w(), q.x(), q.y(), q.z()});
    }
  }
  return b;
}

}  // namespace graspd::train
