// graspd-datagen: makes GP-net+ training data (thesis alg. 5.1-5.3) and lets a person look at it.
//   generate  scenes, labels and noisy images into a dataset folder; resumes an interrupted run
//   show      one image with its labels drawn, as a PNG
//   info      what a dataset holds
// The format is docs/dataset.md (dataset_format.hpp).
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <mutex>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "graspd/common/runtime.hpp"
#include "graspd/common/source_commit.hpp"
#include "graspd/config/config.hpp"
#include "graspd/datagen/dataset.hpp"
#include "graspd/formats/files.hpp"
#include "graspd/sim/episode.hpp"

namespace {

using namespace graspd;
using datagen::DatasetConfig;
using datagen::SceneSummary;
using nlohmann::json;

/// The sums over a dataset's finished scenes.
struct Totals {
  int scenes = 0, tabletop = 0, objects = 0, images = 0;
  long grasps = 0, positive_grasps = 0, positive_pixels = 0, negative_pixels = 0;
  datagen::PhysicsAgreement physics;
  double scene_s = 0, grasps_s = 0, physics_s = 0, images_s = 0;

  void add(const SceneSummary& s) {
    ++scenes;
    tabletop += s.kind == "tabletop";
    objects += s.objects;
    images += s.images;
    grasps += s.grasps;
    positive_grasps += s.positive_grasps;
    positive_pixels += s.positive_pixels;
    negative_pixels += s.negative_pixels;
    physics += s.physics;
    scene_s += s.scene_s;
    grasps_s += s.grasps_s;
    physics_s += s.physics_s;
    images_s += s.images_s;
  }
  double positive_share() const { return grasps ? static_cast<double>(positive_grasps) / grasps : 0; }
};

/// The finished scenes of a dataset, by index (nullopt: not finished).
std::vector<std::optional<SceneSummary>> finished_scenes(const std::string& dir, int scenes) {
  std::vector<std::optional<SceneSummary>> out(static_cast<size_t>(scenes));
  for (int i = 0; i < scenes; ++i) {
    auto j = datagen::read_scene_json(datagen::scene_dir(dir, i));
    if (!j) throw std::runtime_error(j.error());
    if (*j) out[static_cast<size_t>(i)] = SceneSummary::from_json(**j);
  }
  return out;
}

/// The first key path where two JSON objects differ ("" when equal).
std::string first_difference(const json& a, const json& b, const std::string& path = "") {
  if (a.is_object() && b.is_object()) {
    for (const auto& [key, value] : a.items()) {
      if (!b.contains(key)) return path + key;
      if (auto d = first_difference(value, b.at(key), path + key + "."); !d.empty()) return d;
    }
    for (const auto& [key, value] : b.items()) {
      if (!a.contains(key)) return path + key;
    }
    return "";
  }
  return a == b ? "" : (path.empty() ? std::string("(value)") : path.substr(0, path.size() - 1));
}

int generate(const DatasetConfig& config, int scenes, const std::string& dir, int jobs) {
  const std::string commit = source_commit();
  datagen::Manifest manifest;
  if (auto existing = datagen::read_manifest(dir)) {
    manifest = *existing;
    const json asked = datagen::to_json(config);
    if (auto d = first_difference(manifest.generator, asked); !d.empty()) {
      std::string pointer = "/" + d;
      std::replace(pointer.begin(), pointer.end(), '.', '/');
      const auto value = [&](const json& j) {
        return j.contains(json::json_pointer(pointer)) ? j.at(json::json_pointer(pointer)).dump() : "nothing";
      };
      spdlog::error("{} holds a dataset made with other settings: {} is {} there, {} asked for; use another --out, or "
                    "the settings it was made with (graspd-datagen info {})",
                    dir, d, value(manifest.generator), value(asked), dir);
      return 1;
    }
    if (manifest.commit != commit &&
        std::find(manifest.resumed_by.begin(), manifest.resumed_by.end(), commit) == manifest.resumed_by.end()) {
      spdlog::warn("{} was started by commit {}; continuing it with {} (recorded in the manifest)", dir,
                   manifest.commit, commit);
      manifest.resumed_by.push_back(commit);
    }
  } else if (std::filesystem::exists(std::filesystem::path(dir) / "manifest.json")) {
    spdlog::error("{}", existing.error());
    return 1;
  } else {
    manifest.generator = datagen::to_json(config);
    manifest.commit = commit;
    manifest.camera = sim::thesis_camera();
  }
  manifest.scenes = scenes;
  if (auto w = datagen::write_manifest(dir, manifest); !w) {
    spdlog::error("{}", w.error());
    return 1;
  }

  const auto done_before = finished_scenes(dir, scenes);
  std::vector<int> todo;
  Totals totals;
  for (int i = 0; i < scenes; ++i) {
    if (done_before[static_cast<size_t>(i)]) {
      totals.add(*done_before[static_cast<size_t>(i)]);
    } else {
      todo.push_back(i);
    }
  }
  const int resumed = totals.scenes;
  spdlog::info("dataset {}: {} scenes ({} already there, {} to make), {} images each, seed {}, {} jobs, commit {}",
               dir, scenes, resumed, todo.size(), config.images_per_scene, config.seed, jobs, commit);
  if (todo.empty()) return 0;
  const auto catalog = sim::load_object_set(config.object_set, config.object_scaling);

  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards totals and the progress line
  std::string failure;
  const auto t0 = std::chrono::steady_clock::now();
  int made = 0, images_made = 0;
  const auto worker = [&] {
    if (jobs > 1) omp_set_num_threads(1);  // the jobs are the parallelism: no nested teams
    while (!failed && !shutdown_requested()) {
      const size_t k = next++;
      if (k >= todo.size()) return;
      try {
        const auto made_scene = datagen::generate_scene(config, catalog.get(), todo[k], dir, [&] {
          return failed || shutdown_requested();
        });
        if (!made_scene) return;
        const SceneSummary& s = *made_scene;
        std::lock_guard<std::mutex> lock(mutex);
        totals.add(s);
        ++made;
        images_made += s.images;
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double eta = elapsed / made * static_cast<double>(todo.size() - static_cast<size_t>(made));
        spdlog::info("{}/{} scenes: #{} {}, {} objects, {} grasps ({:.0f} % clear), {} positive px · {:.2f} images/s · "
                     "ETA {}",
                     totals.scenes, scenes, s.index, s.kind, s.objects, s.grasps,
                     s.grasps ? 100.0 * s.positive_grasps / s.grasps : 0.0, s.positive_pixels, images_made / elapsed,
                     duration_text(eta));
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failed) failure = "scene " + std::to_string(todo[k]) + ": " + e.what();
        failed = true;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int i = 0; i < jobs; ++i) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (failed) {
    spdlog::error("{}; the scenes finished so far are kept: run the same command again to continue", failure);
    return 1;
  }
  if (shutdown_requested()) {
    spdlog::info("stopped by signal {} after {} new scenes; the same command continues the dataset", shutdown_signal(),
                 made);
    return 0;
  }
  spdlog::info("done: {} scenes, {} images ({} new in {}, {:.2f} images/s); grasps {} ({:.1f} % clear); pixels {} "
               "positive, {} negative; physics agreement {:.1f} % of {} trials",
               totals.scenes, totals.images, images_made, duration_text(elapsed), images_made / elapsed, totals.grasps,
               100 * totals.positive_share(), totals.positive_pixels, totals.negative_pixels,
               100 * totals.physics.agreement(), totals.physics.tried());
  return 0;
}

int show(const std::string& dir, int scene, int image, const std::string& out, int glyphs) {
  auto manifest = datagen::read_manifest(dir);
  if (!manifest) {
    std::cerr << "graspd-datagen: " << manifest.error() << "\n";
    return 1;
  }
  auto record = datagen::read_image(datagen::scene_dir(dir, scene), image);
  if (!record) {
    std::cerr << "graspd-datagen: " << record.error() << "\n";
    return 1;
  }
  const datagen::ImageLabels labels = datagen::to_image_labels(*record);
  const cv::Mat3b picture = datagen::draw_labels(record->depth, labels, manifest->camera, glyphs);
  if (auto d = formats::make_parent_dir(out); !d || !cv::imwrite(out, picture)) {
    std::cerr << "graspd-datagen: cannot write '" << out << "'\n";
    return 1;
  }
  std::cout << "scene " << scene << " image " << image << ": " << record->positives.size() << " positive, "
            << cv::countNonZero(record->label == 1) << " negative pixels; wrote " << out << "\n";
  return 0;
}

int info(const std::string& dir, bool as_json) {
  auto manifest = datagen::read_manifest(dir);
  if (!manifest) {
    std::cerr << "graspd-datagen: " << manifest.error() << "\n";
    return 1;
  }
  Totals t;
  std::map<std::string, int> kinds;
  for (const auto& s : finished_scenes(dir, manifest->scenes)) {
    if (!s) continue;
    t.add(*s);
    ++kinds[s->kind];
  }
  const json j = {{"dir", dir},
                  {"commit", manifest->commit},
                  {"scenes_asked", manifest->scenes},
                  {"scenes", t.scenes},
                  {"kinds", kinds},
                  {"objects", t.objects},
                  {"images", t.images},
                  {"grasps", t.grasps},
                  {"positive_grasps", t.positive_grasps},
                  {"positive_pixels", t.positive_pixels},
                  {"negative_pixels", t.negative_pixels},
                  {"physics", {{"tried", t.physics.tried()}, {"agreement", t.physics.agreement()},
                               {"positives", t.physics.positives}, {"positives_lifted", t.physics.positives_lifted},
                               {"negatives", t.physics.negatives}, {"negatives_lifted", t.physics.negatives_lifted},
                               {"overruns", t.physics.overruns}}},
                  {"seconds", {{"scene", t.scene_s}, {"grasps", t.grasps_s}, {"physics", t.physics_s},
                               {"images", t.images_s}}},
                  {"generator", manifest->generator}};
  if (as_json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << dir << ": " << t.scenes << " of " << manifest->scenes << " scenes (";
  for (auto it = kinds.begin(); it != kinds.end(); ++it) {
    std::cout << (it == kinds.begin() ? "" : ", ") << it->second << " " << it->first;
  }
  std::cout << "), " << t.objects << " objects, " << t.images << " images; made by " << manifest->commit << "\n"
            << "grasps: " << t.grasps << ", " << t.positive_grasps << " with a clear rotation ("
            << std::lround(100 * t.positive_share()) << " %)\n"
            << "pixels: " << t.positive_pixels << " positive, " << t.negative_pixels << " negative\n"
            << "physics: " << t.physics.tried() << " labels tried in the Simbody trial, "
            << std::lround(1000 * t.physics.agreement()) / 10.0 << " % agree (positives lifted "
            << t.physics.positives_lifted << "/" << t.physics.positives << ", negatives lifted "
            << t.physics.negatives_lifted << "/" << t.physics.negatives << ", " << t.physics.overruns << " overruns)\n"
            << "time, summed over scenes: scenes " << duration_text(t.scene_s) << ", grasps "
            << duration_text(t.grasps_s) << ", physics " << duration_text(t.physics_s) << ", images "
            << duration_text(t.images_s) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graspd-datagen: GP-net+ training data (thesis alg. 5.1-5.3): scenes, grasp labels checked "
               "against them, noisy depth images with the labels projected in. Format: docs/dataset.md."};
  app.set_version_flag("--version", std::string("graspd ") + version() + " (" + source_commit() + ")");
  app.require_subcommand(1);

  auto* gen = app.add_subcommand("generate", "make a dataset, or continue one that was interrupted");
  std::string dir, config_file, log_level = "info";
  int scenes = 100, jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  DatasetConfig config;
  std::vector<int> objects{config.min_objects, config.max_objects};
  std::string object_scaling = "none";
  gen->add_option("--out", dir, "dataset folder (created; an existing dataset is continued)")->required();
  gen->add_option("--scenes", scenes, "scenes in the dataset (a finished dataset can be grown)")
      ->check(CLI::Range(1, 1000000));
  gen->add_option("--seed", config.seed, "the dataset is deterministic per seed");
  gen->add_option("--jobs", jobs, "scenes made at once (default: one per core)")->check(CLI::Range(1, 64));
  gen->add_option("--domestic-share", config.domestic_share,
                  "share of scenes on furniture (tables, shelves, sideboards; thesis ch. 5), the rest tabletop")
      ->check(CLI::Range(0.0, 1.0));
  gen->add_option("--objects", objects, "tabletop: MIN MAX objects per scene")->expected(2);
  gen->add_option("--images-per-scene", config.images_per_scene, "cameras per scene")->check(CLI::Range(1, 1000));
  gen->add_option("--grasps-per-object", config.labels.antipodal.max_grasps, "antipodal grasps sampled per object")
      ->check(CLI::Range(1, 1000));
  gen->add_option("--physics-share", config.labels.physics_share,
                  "share of the labelled grasps also tried in the Simbody trial (the labels' agreement with physics)")
      ->check(CLI::Range(0.0, 1.0));
  gen->add_option("--object-set", config.object_set,
                  "objects from this folder instead of the procedural set (as graspd-bench's --object-set)");
  gen->add_flag("!--benchmark-shapes", config.training_shapes,
                "procedural objects: only the benchmarks' kinds, without the flat boxes, small objects and pots "
                "that training adds");
  gen->add_option("--object-scaling", object_scaling, "with --object-set: none, gripper_fit or width_range")
      ->check(CLI::IsMember({"none", "gripper_fit", "width_range"}));
  gen->add_option("--config", config_file,
                  "graspd YAML configuration: its gripper and perception depth range are the data's");
  gen->add_option("--log-level", log_level, "trace, debug, info, warn, error");

  auto* sh = app.add_subcommand("show", "draw one image's labels into a PNG for a person to look at");
  std::string show_dir, out;
  int scene = 0, image = 0, glyphs = 24;
  sh->add_option("dataset", show_dir, "dataset folder")->required();
  sh->add_option("--scene", scene, "scene index")->check(CLI::NonNegativeNumber);
  sh->add_option("--image", image, "image index within the scene")->check(CLI::NonNegativeNumber);
  sh->add_option("--out", out, "PNG to write")->required();
  sh->add_option("--glyphs", glyphs, "positives drawn with their closing line and approach")->check(CLI::Range(0, 1000));

  auto* inf = app.add_subcommand("info", "what a dataset holds: scenes, images, labels, physics agreement, time");
  std::string info_dir;
  bool as_json = false;
  inf->add_option("dataset", info_dir, "dataset folder")->required();
  inf->add_flag("--json", as_json, "as JSON");
  CLI11_PARSE(app, argc, argv);

  try {
    if (*sh) return show(show_dir, scene, image, out, glyphs);
    if (*inf) return info(info_dir, as_json);
    setup_logging("datagen", log_level);
    install_shutdown_handlers();
    const Config service_config = load_config(config_file);
    config.gripper = service_config.gripper;
    config.image.min_depth = service_config.perception.min_depth;
    config.image.max_depth = service_config.perception.max_depth;
    config.min_objects = objects[0];
    config.max_objects = objects[1];
    config.object_scaling = sim::parse_object_scaling(object_scaling);
    if (const auto errors = config.validate(); !errors.empty()) {
      for (const auto& e : errors) spdlog::error("{}", e);
      return 1;
    }
    return generate(config, scenes, dir, jobs);
  } catch (const std::exception& e) {
    std::cerr << "graspd-datagen: " << e.what() << "\n";
    return 1;
  }
}
