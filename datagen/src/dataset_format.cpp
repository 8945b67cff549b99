#include "graspd/datagen/dataset_format.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <type_traits>

#include <opencv2/imgcodecs.hpp>

#include "graspd/formats/files.hpp"

namespace graspd::datagen {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

static_assert(sizeof(PositivePixel) == 56 && std::is_trivially_copyable_v<PositivePixel>,
              "PositivePixel is stored as it lies in memory: 12 float32 and 2 uint32");

/// Writes `text` to `path` through a temporary file and a rename, so a reader never sees half of it.
tl::expected<void, std::string> write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    if (!out.flush()) return tl::unexpected("cannot write '" + tmp.string() + "'");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return tl::unexpected("cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
  return {};
}

tl::expected<json, std::string> read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return tl::unexpected("cannot read '" + path.string() + "'");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    return tl::unexpected("'" + path.string() + "' is not valid JSON: " + e.what());
  }
}

}  // namespace

tl::expected<void, std::string> write_manifest(const std::string& dir, const Manifest& m) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "scenes", ec);
  if (ec) return tl::unexpected("cannot create '" + dir + "/scenes': " + ec.message());
  const json j = {{"format", kDatasetFormat},
                  {"format_version", kDatasetFormatVersion},
                  {"commit", m.commit},
                  {"resumed_by", m.resumed_by},
                  {"scenes", m.scenes},
                  {"camera",
                   {{"width", m.camera.width},
                    {"height", m.camera.height},
                    {"fx", m.camera.fx},
                    {"fy", m.camera.fy},
                    {"cx", m.camera.cx},
                    {"cy", m.camera.cy}}},
                  {"generator", m.generator}};
  return write_atomically(fs::path(dir) / "manifest.json", j.dump(2) + "\n");
}

tl::expected<Manifest, std::string> read_manifest(const std::string& dir) {
  const fs::path path = fs::path(dir) / "manifest.json";
  auto j = read_json(path);
  if (!j) return tl::unexpected(j.error());
  try {
    if (j->at("format").get<std::string>() != kDatasetFormat) {
      return tl::unexpected("'" + path.string() + "' is not a graspd dataset manifest");
    }
    if (const int version = j->at("format_version").get<int>(); version != kDatasetFormatVersion) {
      return tl::unexpected("'" + path.string() + "' has format version " + std::to_string(version) + ", this build reads " +
                            std::to_string(kDatasetFormatVersion));
    }
    Manifest m;
    m.commit = j->at("commit").get<std::string>();
    m.resumed_by = j->value("resumed_by", std::vector<std::string>{});
    m.scenes = j->at("scenes").get<int>();
    const json& c = j->at("camera");
    m.camera.width = c.at("width").get<int>();
    m.camera.height = c.at("height").get<int>();
    m.camera.fx = c.at("fx").get<double>();
    m.camera.fy = c.at("fy").get<double>();
    m.camera.cx = c.at("cx").get<double>();
    m.camera.cy = c.at("cy").get<double>();
    m.generator = j->at("generator");
    return m;
  } catch (const json::exception& e) {
    return tl::unexpected("'" + path.string() + "': " + e.what());
  }
}

std::string scene_dir(const std::string& dir, int scene) {
  char name[16];
  std::snprintf(name, sizeof name, "%06d", scene);
  return (fs::path(dir) / "scenes" / name).string();
}

std::string image_file(const std::string& scene_folder, int image, const std::string& what) {
  char prefix[16];
  std::snprintf(prefix, sizeof prefix, "%02d_", image);
  return (fs::path(scene_folder) / (prefix + what)).string();
}

tl::expected<void, std::string> write_image(const std::string& folder, int image, const ImageRecord& r) {
  const std::string depth = image_file(folder, image, "depth.png"), labels = image_file(folder, image, "labels.png"),
                    positives = image_file(folder, image, "positives.f32");
  if (!formats::write_depth_png(depth, r.depth)) return tl::unexpected("cannot write '" + depth + "'");
  if (!cv::imwrite(labels, r.label)) return tl::unexpected("cannot write '" + labels + "'");
  std::ofstream out(positives, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(r.positives.data()),
            static_cast<std::streamsize>(r.positives.size() * sizeof(PositivePixel)));
  if (!out.flush()) return tl::unexpected("cannot write '" + positives + "'");
  return {};
}

tl::expected<ImageRecord, std::string> read_image(const std::string& folder, int image) {
  ImageRecord r;
  const std::string depth = image_file(folder, image, "depth.png"), labels = image_file(folder, image, "labels.png"),
                    positives = image_file(folder, image, "positives.f32");
  if (!fs::exists(depth)) return tl::unexpected("no image " + std::to_string(image) + " in '" + folder + "' (" + depth + ")");
  const cv::Mat mm = cv::imread(depth, cv::IMREAD_UNCHANGED);
  if (mm.empty() || mm.type() != CV_16UC1) return tl::unexpected("'" + depth + "' is missing or not a 16-bit PNG");
  r.depth = formats::depth_in_metres(mm, 0.001);
  r.label = cv::imread(labels, cv::IMREAD_UNCHANGED);
  if (r.label.empty() || r.label.size() != r.depth.size()) {
    return tl::unexpected("'" + labels + "' is missing or not the size of its depth image");
  }
  std::ifstream in(positives, std::ios::binary);
  if (!in) return tl::unexpected("cannot read '" + positives + "'");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() % sizeof(PositivePixel) != 0) {
    return tl::unexpected("'" + positives + "' is not a whole number of " + std::to_string(sizeof(PositivePixel)) +
                          "-byte records");
  }
  r.positives.resize(bytes.size() / sizeof(PositivePixel));
  std::copy(bytes.begin(), bytes.end(), reinterpret_cast<char*>(r.positives.data()));
  for (const PositivePixel& p : r.positives) {
    const int u = static_cast<int>(p.u), v = static_cast<int>(p.v);
    if (u < 0 || v < 0 || u >= r.label.cols || v >= r.label.rows || r.label(v, u) != 2) {
      return tl::unexpected("'" + positives + "' has a positive at (" + std::to_string(u) + ", " + std::to_string(v) +
                            ") that its label image does not mark");
    }
    if (p.turns > 32 || (p.turns < 32 && (p.clear_turns >> p.turns) != 0)) {
      return tl::unexpected("'" + positives + "' has a positive at (" + std::to_string(u) + ", " + std::to_string(v) +
                            ") whose clear turns do not fit its " + std::to_string(p.turns) + " turns");
    }
  }
  return r;
}

std::vector<Eigen::Quaternionf> equally_good_orientations(const PositivePixel& p) {
  const Eigen::Quaternionf label = Eigen::Quaternionf(p.qw, p.qx, p.qy, p.qz).normalized();
  std::vector<Eigen::Quaternionf> out{label};
  const auto add = [&out](const Eigen::Quaternionf& q) {
    for (const Eigen::Quaternionf& o : out) {
      if (std::abs(o.dot(q)) > 1 - 1e-5f) return;  // q and -q are one rotation
    }
    out.push_back(q);
  };
  const int n = static_cast<int>(p.turns);
  const Eigen::Quaternionf turn0 = Eigen::Quaternionf(p.turn0_w, p.turn0_x, p.turn0_y, p.turn0_z).normalized();
  const auto clear = [&](int j) { return ((p.clear_turns >> static_cast<unsigned>(((j % n) + n) % n)) & 1u) != 0; };
  for (int j = 0; j < n; ++j) {
    if (clear(j) && clear(j - 1) && clear(j + 1)) {
      add(turn0 * Eigen::Quaternionf(Eigen::AngleAxisf(2 * static_cast<float>(M_PI) * j / n, Eigen::Vector3f::UnitX())));
    }
  }
  const Eigen::Quaternionf half_turn(Eigen::AngleAxisf(static_cast<float>(M_PI), Eigen::Vector3f::UnitZ()));
  for (size_t k = 0, count = out.size(); k < count; ++k) add(out[k] * half_turn);
  return out;
}

tl::expected<void, std::string> write_scene_json(const std::string& folder, const json& scene) {
  return write_atomically(fs::path(folder) / "scene.json", scene.dump(1) + "\n");
}

tl::expected<std::optional<json>, std::string> read_scene_json(const std::string& folder) {
  const fs::path path = fs::path(folder) / "scene.json";
  if (!fs::exists(path)) return std::optional<json>{};
  auto j = read_json(path);
  if (!j) return tl::unexpected(j.error());
  return std::optional<json>(std::move(*j));
}

json pose_to_json(const Eigen::Isometry3d& T) {
  std::vector<double> m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.push_back(T.matrix()(r, c));
  return m;
}

tl::expected<Eigen::Isometry3d, std::string> pose_from_json(const json& j) {
  if (!j.is_array() || j.size() != 16) return tl::unexpected(std::string("a pose must be 16 numbers, row-major"));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      if (!j[static_cast<size_t>(4 * r + c)].is_number()) return tl::unexpected(std::string("a pose must be numbers"));
      T.matrix()(r, c) = j[static_cast<size_t>(4 * r + c)].get<double>();
    }
  return T;
}

}  // namespace graspd::datagen
