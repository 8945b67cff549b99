// graspd-train: trains GP-net+ on a graspd-datagen dataset with libtorch on the CPU, and exports
// it as ONNX for the inference process (which runs it with OpenCV DNN and never links libtorch).
//   train   a run folder: settings, checkpoints (resumable), losses.csv, curves.png, model.onnx
//   export  a run's checkpoint as ONNX, checked against libtorch through OpenCV DNN
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include "gpnet_model.hpp"
#include "graspd/common/fingerprint.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/common/source_commit.hpp"
#include "graspd/inference/gpnet_proposer.hpp"
#include "onnx_export.hpp"
#include "training_data.hpp"

namespace {

namespace fs = std::filesystem;
using namespace graspd;
using namespace graspd::train;
using nlohmann::json;

/// libtorch trains 5x slower with glibc's malloc here (docs/architecture.md): unless told not to, the trainer
/// starts itself again under jemalloc when Debian's libjemalloc2 is installed.
void reexec_under_jemalloc(char** argv) {
  const char* library = "/usr/lib/x86_64-linux-gnu/libjemalloc.so.2";
  const char* preload = std::getenv("LD_PRELOAD");
  if (std::getenv("GRASPD_TRAIN_NO_JEMALLOC") || (preload && std::strstr(preload, "jemalloc")) || !fs::exists(library)) {
    return;
  }
  setenv("LD_PRELOAD", library, 1);
  setenv("MALLOC_CONF", "dirty_decay_ms:-1,muzzy_decay_ms:-1", 0);
  execv("/proc/self/exe", argv);  // returns only on failure: go on with glibc's malloc
}

json arch_to_json(const NetArch& a) {
  return {{"stem", a.stem}, {"c1", a.c1}, {"c2", a.c2}, {"c3", a.c3}, {"d1", a.d1},
          {"d2", a.d2},     {"head_block", a.head_block}, {"input_pool", a.input_pool}, {"d0", a.d0},
          {"input_conv", a.input_conv}};
}
/// Runs trained before head_block, input_pool, d0 and input_conv were choices have the block, no
/// pooling, no decoder level at the stem and no input convolution.
NetArch arch_from_json(const json& a) {
  return {a.at("stem").get<int>(), a.at("c1").get<int>(),         a.at("c2").get<int>(),
          a.at("c3").get<int>(),   a.at("d1").get<int>(),         a.at("d2").get<int>(),
          a.value("head_block", true), a.value("input_pool", 1), a.value("d0", 0),
          a.value("input_conv", 0)};
}

struct TrainSettings {
  std::vector<std::string> data;  ///< dataset folders: one, or chunks made with different seeds
  int steps = 3000, batch = 8, crop_rows = 240, crop_cols = 320;
  double learning_rate = 1e-3;
  uint64_t seed = 1;
  int validation_every_scene = 10;  ///< every n-th scene validates
  int validate_every = 250;         ///< steps between validations (and checkpoints)
  int validation_images = 48;       ///< validation images per validation, whole frames
  LossConfig loss;
  NetArch arch;

  json to_json() const {
    std::vector<std::string> folders;
    for (const auto& d : data) folders.push_back(fs::absolute(d).string());
    return {{"data", folders},
            {"steps", steps},
            {"batch", batch},
            {"crop", {crop_rows, crop_cols}},
            {"learning_rate", learning_rate},
            {"seed", seed},
            {"validation_every_scene", validation_every_scene},
            {"validate_every", validate_every},
            {"validation_images", validation_images},
            {"loss", {{"positive_weight", loss.positive_weight}, {"rotation_weight", loss.rotation_weight},
                      {"width_weight", loss.width_weight},
                      {"rotation_target", loss.rotation_target == RotationTarget::nearest ? "nearest" : "label"}}},
            {"arch", arch_to_json(arch)}};
  }
};

/// What the dataset fixes: the network's depth range and the gripper opening it learns widths for.
struct DataFacts {
  inference::GpnetInputConfig input;
  double max_opening = 0.08;
  std::string fingerprint;  ///< of manifest.json; of several chunks, theirs joined by ","
};

DataFacts data_facts(const std::vector<std::string>& data, const datagen::Manifest& m) {
  DataFacts f;
  f.input.min_depth = m.generator.at("image").at("min_depth").get<double>();
  f.input.max_depth = m.generator.at("image").at("max_depth").get<double>();
  f.max_opening = m.generator.at("gripper").at("max_opening").get<double>();
  for (const auto& d : data) {
    if (!f.fingerprint.empty()) f.fingerprint += ",";
    f.fingerprint += file_fingerprint((fs::path(d) / "manifest.json").string()).value_or("unreadable");
  }
  return f;
}

/// A run's "data" setting: a list of folders, or the one folder of runs before chunks.
std::vector<std::string> data_of(const json& settings) {
  const json& d = settings.at("data");
  if (d.is_string()) return {d.get<std::string>()};
  return d.get<std::vector<std::string>>();
}

std::vector<datagen::ImageRecord> load(const std::vector<ImageRef>& refs) {
  std::vector<datagen::ImageRecord> out;
  for (const ImageRef& r : refs) {
    auto im = datagen::read_image(r.folder, r.image);
    if (!im) throw std::runtime_error(im.error());
    out.push_back(std::move(*im));
  }
  return out;
}

/// The batch of training step `step`: its images and crops depend on (seed, step) only.
Batch training_batch(const TrainSettings& s, const TrainingSplit& split, const DataFacts& f, int step) {
  std::mt19937_64 rng(s.seed * 1000003ULL + static_cast<uint64_t>(step));
  std::vector<ImageRef> refs;
  std::uniform_int_distribution<size_t> pick(0, split.train.size() - 1);
  for (int i = 0; i < s.batch; ++i) refs.push_back(split.train[pick(rng)]);
  return make_batch(load(refs), s.crop_rows, s.crop_cols, f.input, f.max_opening, &rng);
}

struct Validation {
  double loss = 0, balanced_accuracy = 0, rotation_error_deg = 0, width_error_mm = 0, nearest_rotation_error_deg = 0;
};

Validation validate(Gpnet& net, const TrainSettings& s, const TrainingSplit& split, const DataFacts& f) {
  torch::NoGradGuard no_grad;
  net->eval();
  Metrics metrics;
  double loss = 0;
  const size_t n = std::min(split.validation.size(), static_cast<size_t>(s.validation_images));
  for (size_t i = 0; i < n; ++i) {
    // Spread over the validation scenes: the same images at every validation.
    const ImageRef& ref = split.validation[i * split.validation.size() / n];
    const auto images = load({ref});
    BatchTensors b = to_tensors(make_batch(images, images[0].depth.rows, images[0].depth.cols, f.input, f.max_opening, nullptr));
    const GpnetOutputs out = split_head(net->forward(b.input));
    loss += gpnet_loss(out, b.target, s.loss).total.item<double>();
    metrics.add(out, b.target, f.max_opening);
  }
  net->train();
  Validation v;
  v.loss = n ? loss / static_cast<double>(n) : 0;
  v.balanced_accuracy = metrics.balanced_accuracy();
  v.rotation_error_deg = metrics.mean_rotation_error_deg();
  v.nearest_rotation_error_deg = metrics.mean_nearest_rotation_error_deg();
  v.width_error_mm = metrics.mean_width_error_mm();
  return v;
}

/// The learning curves as a picture: losses (log scale) above, validation accuracy and rotation
/// error below.
void plot_curves(const std::string& csv, const std::string& png) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::array<double, 11>> rows;
  while (std::getline(in, line)) {
    std::array<double, 11> r{NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN};
    std::stringstream ss(line);
    std::string cell;
    for (size_t k = 0; k < r.size() && std::getline(ss, cell, ','); ++k) r[k] = cell.empty() ? NAN : std::stod(cell);
    rows.push_back(r);
  }
  const int W = 900, H = 620, left = 70, right = 20, top = 30, mid = 330, bottom = 40;
  cv::Mat3b img(H, W, cv::Vec3b(255, 255, 255));
  if (rows.empty()) {
    cv::imwrite(png, img);
    return;
  }
  const double max_step = std::max(1.0, rows.back()[0]);
  double lo = 1e9, hi = -1e9;
  for (const auto& r : rows)
    for (int k : {1, 5})
      if (std::isfinite(r[k]) && r[k] > 0) lo = std::min(lo, std::log10(r[k])), hi = std::max(hi, std::log10(r[k]));
  if (!(hi > lo)) hi = lo + 1;
  const auto X = [&](double step) { return left + static_cast<int>((W - left - right) * step / max_step); };
  const auto Y1 = [&](double v) { return top + static_cast<int>((mid - top - 20) * (hi - std::log10(v)) / (hi - lo)); };
  const auto Y2 = [&](double v) { return mid + 20 + static_cast<int>((H - bottom - mid - 20) * (1 - v)); };
  const auto series = [&](int k, auto y, const cv::Scalar& colour) {
    cv::Point last(-1, -1);
    for (const auto& r : rows) {
      if (!std::isfinite(r[k]) || (k == 1 || k == 5 ? r[k] <= 0 : false)) continue;
      const cv::Point p(X(r[0]), y(r[k]));
      if (last.x >= 0) cv::line(img, last, p, colour, 2, cv::LINE_AA);
      last = p;
    }
  };
  cv::rectangle(img, {left, top}, {W - right, mid - 20}, cv::Scalar(200, 200, 200));
  cv::rectangle(img, {left, mid + 20}, {W - right, H - bottom}, cv::Scalar(200, 200, 200));
  series(1, Y1, cv::Scalar(200, 120, 30));   // training loss
  series(5, Y1, cv::Scalar(30, 30, 220));    // validation loss
  series(6, Y2, cv::Scalar(30, 150, 30));    // balanced accuracy
  series(7, [&](double deg) { return Y2(std::min(1.0, deg / 90)); }, cv::Scalar(160, 60, 160));
  series(10, [&](double deg) { return Y2(std::min(1.0, deg / 90)); }, cv::Scalar(0, 140, 255));
  const auto text = [&](const std::string& s, cv::Point p, const cv::Scalar& c) {
    cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, 0.5, c, 1, cv::LINE_AA);
  };
  text("loss (log10 " + cv::format("%.2f .. %.2f", lo, hi) + "): training (blue), validation (red)", {left, top - 10},
       cv::Scalar(0, 0, 0));
  text("validation: accuracy 0..1 (green), rotation error 0..90 deg: label (purple), nearest (orange)", {left, mid + 12},
       cv::Scalar(0, 0, 0));
  text("step 0", {left, H - 15}, cv::Scalar(0, 0, 0));
  text(cv::format("step %.0f", max_step), {W - right - 90, H - 15}, cv::Scalar(0, 0, 0));
  cv::imwrite(png, img);
}

/// Writes the run's model as ONNX and checks it against libtorch on a validation image.
int export_model(Gpnet& net, const json& run, const std::string& out, const TrainingSplit& split,
                 const DataFacts& facts, int steps_done, double threshold = 0) {
  const std::string stride = std::to_string(net->output_stride());
  const std::string multiple = std::to_string(net->size_multiple());
  std::vector<std::pair<std::string, std::string>> metadata = {
      {"graspd.model", "gpnet"},
      {"graspd.format_version", std::to_string(inference::kGpnetFormatVersion)},
      {"graspd.input", "2 planes: (z - min_depth) / (max_depth - min_depth), valid; H and W multiples of " + multiple},
      {"graspd.output", "head (6, H / " + stride + ", W / " + stride +
                            "): quality logit, quaternion w x y z, width logit; upsample x" + stride +
                            " (bilinear, half-pixel), then sigmoid, normalise, sigmoid"},
      {"graspd.output_stride", stride},
      {"graspd.size_multiple", multiple},
      {"graspd.min_depth", std::to_string(facts.input.min_depth)},
      {"graspd.max_depth", std::to_string(facts.input.max_depth)},
      {"graspd.max_opening", std::to_string(facts.max_opening)},
      {"graspd.dataset_manifest_fnv1a64", facts.fingerprint},
      {"graspd.dataset_commit", split.manifest.commit},
      {"graspd.training_steps", std::to_string(steps_done)},
      {"graspd.training", run.dump()},
      {"graspd.version", std::string(version()) + " " + source_commit()}};
  if (threshold > 0) metadata.emplace_back("graspd.threshold", std::to_string(threshold));
  if (auto w = write_gpnet_onnx(out, fold_for_export(net, metadata)); !w) {
    spdlog::error("{}", w.error());
    return 1;
  }
  const ImageRef& ref = split.validation.empty() ? split.train.front() : split.validation.front();
  const auto images = load({ref});
  BatchTensors b = to_tensors(make_batch(images, images[0].depth.rows, images[0].depth.cols, facts.input,
                                        facts.max_opening, nullptr));
  std::array<double, 3> parts{};
  const double diff = largest_onnx_difference(net, out, b.input, &parts);
  spdlog::info("wrote {} ({} kB); libtorch and OpenCV DNN agree to {:.2e} on scene {} image {} (quality {:.1e}, "
               "rotation {:.1e}, width {:.1e})",
               out, fs::file_size(out) / 1024, diff, ref.scene, ref.image, parts[0], parts[1], parts[2]);
  if (!(diff <= 1e-4)) {
    spdlog::error("OpenCV DNN's outputs differ from libtorch's by {:.2e} (> 1e-4): {} is not usable", diff, out);
    return 1;
  }
  return 0;
}

int run_training(const TrainSettings& s, const std::string& run_dir, int threads) {
  torch::set_num_threads(threads);
  torch::manual_seed(static_cast<uint64_t>(s.seed));
  auto split = split_dataset(s.data, s.validation_every_scene);
  if (!split) {
    spdlog::error("{}", split.error());
    return 1;
  }
  const DataFacts facts = data_facts(s.data, split->manifest);
  fs::create_directories(run_dir);
  const fs::path dir(run_dir), settings_file = dir / "settings.json", state_file = dir / "state.json",
                 checkpoint = dir / "checkpoint.pt", optimizer_file = dir / "optimizer.pt", csv = dir / "losses.csv";
  json settings = s.to_json();
  settings["dataset_manifest_fnv1a64"] = facts.fingerprint;
  json saved_settings = settings;
  saved_settings.erase("steps");  // a run can be continued to more steps

  Gpnet net(s.arch);
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(s.learning_rate));
  int step = 0;
  if (fs::exists(state_file)) {
    json before = json::parse(std::ifstream(settings_file));
    before.erase("steps");
    if (before != saved_settings) {
      spdlog::error("{} is a run with other settings ({}); use another --out or the same options", run_dir,
                    before.dump());
      return 1;
    }
    torch::load(net, checkpoint.string());
    torch::load(optimizer, optimizer_file.string());
    step = json::parse(std::ifstream(state_file)).at("step").get<int>();
    spdlog::info("continuing {} at step {}", run_dir, step);
  } else {
    std::ofstream(csv) << "step,train_loss,quality,rotation,width,val_loss,val_balanced_accuracy,val_rotation_deg,"
                          "val_width_mm,seconds,val_nearest_rotation_deg\n";
  }
  std::ofstream(settings_file) << settings.dump(2) << "\n";
  int64_t parameters = 0;
  for (const auto& p : net->parameters()) parameters += p.numel();
  spdlog::info("training {} parameters on {} images ({} validation) of {}: {} steps of {} crops {}x{}, {} threads, "
               "commit {}",
               parameters, split->train.size(), split->validation.size(), settings.at("data").dump(), s.steps, s.batch,
               s.crop_rows,
               s.crop_cols, threads, source_commit());

  const auto t0 = std::chrono::steady_clock::now();
  const int first = step;
  double window_loss = 0, window_q = 0, window_r = 0, window_w = 0;
  int window = 0;
  std::future<Batch> next = std::async(std::launch::async, training_batch, std::cref(s), std::cref(*split),
                                       std::cref(facts), step);
  net->train();
  while (step < s.steps && !shutdown_requested()) {
    BatchTensors b = to_tensors(next.get());
    if (step + 1 < s.steps) {
      next = std::async(std::launch::async, training_batch, std::cref(s), std::cref(*split), std::cref(facts), step + 1);
    }
    // Cosine decay from the learning rate to 5 % of it over the run.
    const double lr = s.learning_rate * (0.05 + 0.95 * 0.5 * (1 + std::cos(M_PI * step / s.steps)));
    for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    optimizer.zero_grad();
    const LossParts l = gpnet_loss(split_head(net->forward(b.input)), b.target, s.loss);
    l.total.backward();
    optimizer.step();
    ++step;
    window_loss += l.total.item<double>();
    window_q += l.quality.item<double>();
    window_r += l.rotation.item<double>();
    window_w += l.width.item<double>();
    ++window;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const bool validating = step % s.validate_every == 0 || step == s.steps;
    if (step % 25 == 0 || validating) {
      const double per_step = elapsed / (step - first);
      spdlog::info("step {}/{} · loss {:.4f} (quality {:.4f}, rotation {:.3f}, width {:.3f}) · {:.2f} s/step · ETA {}",
                   step, s.steps, window_loss / window, window_q / window, window_r / window, window_w / window,
                   per_step, duration_text(per_step * (s.steps - step)));
    }
    if (!validating) continue;
    const Validation v = split->validation.empty() ? Validation{} : validate(net, s, *split, facts);
    spdlog::info("validation at step {}: loss {:.4f}, balanced accuracy {:.3f}, rotation error {:.1f} deg to the "
                 "label, {:.1f} deg to the nearest equally good, width error {:.1f} mm",
                 step, v.loss, v.balanced_accuracy, v.rotation_error_deg, v.nearest_rotation_error_deg,
                 v.width_error_mm);
    std::ofstream(csv, std::ios::app) << step << "," << window_loss / window << "," << window_q / window << ","
                                      << window_r / window << "," << window_w / window << "," << v.loss << ","
                                      << v.balanced_accuracy << "," << v.rotation_error_deg << "," << v.width_error_mm
                                      << "," << elapsed << "," << v.nearest_rotation_error_deg << "\n";
    window_loss = window_q = window_r = window_w = 0;
    window = 0;
    torch::save(net, checkpoint.string());
    torch::save(optimizer, optimizer_file.string());
    std::ofstream(state_file) << json{{"step", step}, {"validation", {{"loss", v.loss},
                                                                       {"balanced_accuracy", v.balanced_accuracy},
                                                                       {"rotation_error_deg", v.rotation_error_deg},
                                                                       {"nearest_rotation_error_deg",
                                                                        v.nearest_rotation_error_deg},
                                                                       {"width_error_mm", v.width_error_mm}}}}
                                       .dump(2)
                              << "\n";
    plot_curves(csv.string(), (dir / "curves.png").string());
  }
  if (next.valid()) next.wait();
  if (shutdown_requested()) {
    spdlog::info("stopped at step {}; the last checkpoint is step {}: the same command continues", step,
                 json::parse(std::ifstream(state_file)).at("step").get<int>());
    return 0;
  }
  spdlog::info("trained to step {} in {}", step,
               duration_text(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()));
  return export_model(net, settings, (dir / "model.onnx").string(), *split, facts, step);
}

int export_run(const std::string& run_dir, const std::string& out, double threshold) {
  const fs::path dir(run_dir);
  if (!fs::exists(dir / "state.json")) {
    spdlog::error("{} has no checkpoint (state.json)", run_dir);
    return 1;
  }
  const json settings = json::parse(std::ifstream(dir / "settings.json"));
  TrainSettings s;
  s.data = data_of(settings);
  s.validation_every_scene = settings.at("validation_every_scene").get<int>();
  s.arch = arch_from_json(settings.at("arch"));
  auto split = split_dataset(s.data, s.validation_every_scene);
  if (!split) {
    spdlog::error("{}", split.error());
    return 1;
  }
  Gpnet net(s.arch);
  torch::load(net, (dir / "checkpoint.pt").string());
  const int step = json::parse(std::ifstream(dir / "state.json")).at("step").get<int>();
  return export_model(net, settings, out, *split, data_facts(s.data, split->manifest), step, threshold);
}

/// The held-out metrics of an exported model on a dataset it was not trained on, run as graspd runs
/// it (OpenCV DNN on the ONNX file), over whole images: balanced accuracy of the quality map at
/// labelled pixels (0.5), rotation and width errors at positives.
int evaluate_model(const std::string& onnx, const std::string& data, int max_images, const std::string& json_out) {
  auto split = split_dataset({data}, 0);  // no validation split: every scene is held out from the model
  if (!split) {
    spdlog::error("{}", split.error());
    return 1;
  }
  const auto info = inference::read_gpnet_model_info(onnx);
  const DataFacts facts = data_facts({data}, split->manifest);
  if (std::abs(info.max_opening - facts.max_opening) > 1e-6) {
    spdlog::error("{} is for a {:.3f} m opening, the dataset's gripper opens {:.3f} m", onnx, info.max_opening,
                  facts.max_opening);
    return 1;
  }
  OnnxGpnet net(onnx, info.output_stride);
  Metrics metrics;
  const std::vector<ImageRef>& all = split->train;
  const size_t n = max_images > 0 ? std::min(all.size(), static_cast<size_t>(max_images)) : all.size();
  std::map<std::string, Metrics> per_kind;
  for (size_t i = 0; i < n && !shutdown_requested(); ++i) {
    const ImageRef& ref = all[i * all.size() / n];  // spread over the scenes
    const auto images = load({ref});
    BatchTensors b = to_tensors(make_batch(images, images[0].depth.rows, images[0].depth.cols, info.input,
                                           info.max_opening, nullptr));
    const torch::Tensor head = net.head(b.input);
    if (!head.defined()) {
      spdlog::error("{}: its output does not have the size of a format-{} head", onnx, inference::kGpnetFormatVersion);
      return 1;
    }
    const GpnetOutputs out = split_head(upsample(head, info.output_stride));
    metrics.add(out, b.target, info.max_opening);
    const std::string kind = json::parse(std::ifstream(fs::path(ref.folder) / "scene.json")).value("kind", "?");
    per_kind[kind].add(out, b.target, info.max_opening);
    if ((i + 1) % 50 == 0) spdlog::info("{}/{} images", i + 1, n);
  }
  const auto report = [](const Metrics& m) {
    return json{{"balanced_accuracy", m.balanced_accuracy()},
                {"true_positive_rate", m.positives ? m.true_positives / m.positives : 0.0},
                {"true_negative_rate", m.negatives ? m.true_negatives / m.negatives : 0.0},
                {"rotation_error_deg", m.mean_rotation_error_deg()},
                {"nearest_rotation_error_deg", m.mean_nearest_rotation_error_deg()},
                {"width_error_mm", m.mean_width_error_mm()},
                {"positive_pixels", m.positives},
                {"negative_pixels", m.negatives}};
  };
  json j = report(metrics);
  j["model"] = onnx;
  j["model_fnv1a64"] = info.fingerprint;
  j["data"] = fs::absolute(data).string();
  j["data_manifest_fnv1a64"] = facts.fingerprint;
  j["images"] = n;
  for (const auto& [kind, m] : per_kind) j["per_kind"][kind] = report(m);
  spdlog::info("{} on {} ({} images): balanced accuracy {:.3f} (positives {:.3f}, negatives {:.3f}), rotation "
               "error {:.1f} deg to the label, {:.1f} deg to the nearest equally good, width error {:.1f} mm",
               fs::path(onnx).filename().string(), data, n, metrics.balanced_accuracy(),
               j["true_positive_rate"].get<double>(), j["true_negative_rate"].get<double>(),
               metrics.mean_rotation_error_deg(), metrics.mean_nearest_rotation_error_deg(), metrics.mean_width_error_mm());
  for (const auto& [kind, m] : per_kind) {
    spdlog::info("  {:<12} balanced accuracy {:.3f}, rotation error {:.1f} / {:.1f} deg, width error {:.1f} mm ({} "
                 "positive px)",
                 kind, m.balanced_accuracy(), m.mean_rotation_error_deg(), m.mean_nearest_rotation_error_deg(),
                 m.mean_width_error_mm(), m.positives);
  }
  if (!json_out.empty()) {
    std::ofstream(json_out) << j.dump(2) << "\n";
    spdlog::info("wrote {}", json_out);
  }
  return shutdown_requested() ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  reexec_under_jemalloc(argv);
  CLI::App app{"graspd-train: trains GP-net+ (libtorch, CPU) on a graspd-datagen dataset and exports it as ONNX "
               "for graspd's gpnet proposer."};
  app.set_version_flag("--version", std::string("graspd ") + version() + " (" + source_commit() + ")");
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");

  auto* tr = app.add_subcommand("train", "train (or continue) a run; writes model.onnx into the run folder at the end");
  TrainSettings s;
  std::string run_dir;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<int> crop{s.crop_rows, s.crop_cols};
  tr->add_option("--data", s.data,
                 "dataset folders (graspd-datagen generate): one, or chunks made with different seeds")
      ->required()
      ->expected(1, 1000);
  std::string rotation_target = "nearest";
  tr->add_option("--rotation-target", rotation_target,
                 "what the rotation loss fits at a positive: the nearest of its equally good orientations, or the "
                 "label's one")
      ->check(CLI::IsMember({"nearest", "label"}));
  tr->add_option("--out", run_dir, "run folder (created; an existing run is continued)")->required();
  tr->add_option("--steps", s.steps, "training steps in all (a finished run can be continued to more)")
      ->check(CLI::Range(1, 10000000));
  tr->add_option("--batch", s.batch, "crops per step")->check(CLI::Range(1, 256));
  tr->add_option("--crop", crop,
                 "ROWS COLS of the random crops (multiples of 16, of 32 with --input-pool 2 or --input-conv)")
      ->expected(2);
  tr->add_option("--learning-rate", s.learning_rate, "Adam's learning rate at the start (cosine decay to 5 % of it)")->check(CLI::PositiveNumber);
  tr->add_option("--seed", s.seed, "initial weights, images and crops are deterministic per seed");
  tr->add_option("--threads", threads, "libtorch threads (default: one per core)")->check(CLI::Range(1, 64));
  tr->add_option("--validate-every", s.validate_every, "steps between validations and checkpoints")
      ->check(CLI::Range(1, 1000000));
  tr->add_option("--validation-images", s.validation_images, "whole validation images per validation")
      ->check(CLI::Range(1, 100000));
  std::vector<int> widths{s.arch.stem, s.arch.c1, s.arch.c2, s.arch.c3, s.arch.d1, s.arch.d2};
  tr->add_option("--widths", widths,
                 "STEM C1 C2 C3 D1 D2: channels of the stem (1/2), the encoder at 1/4, 1/8, 1/16 and the decoder "
                 "at 1/8, 1/4 of the (pooled) input")
      ->expected(6)
      ->check(CLI::Range(1, 1024));
  tr->add_flag("--head-block,!--no-head-block", s.arch.head_block,
               "one more separable block at the last decoder level before the output");
  tr->add_option("--input-pool", s.arch.input_pool,
                 "average the input over N x N pixels before the stem: 1 (the shipped model) runs the network on "
                 "every pixel, 2 its encoder on a quarter of them (crops: multiples of 32)")
      ->check(CLI::IsMember({1, 2}));
  tr->add_option("--input-conv", s.arch.input_conv,
                 "channels of a learned 3x3 stride-2 convolution of the full-resolution input before the stem, "
                 "instead of --input-pool 2's average (0: none; crops: multiples of 32)")
      ->check(CLI::Range(0, 1024));
  tr->add_option("--stem-decoder", s.arch.d0,
                 "channels of one more decoder level at the stem's resolution, the stem its skip (0: none); "
                 "with --input-pool 2 it keeps the head at 1/4 of the image")
      ->check(CLI::Range(0, 1024));
  tr->add_option("--positive-weight", s.loss.positive_weight, "a positive pixel's weight in the quality loss")
      ->check(CLI::PositiveNumber);
  tr->add_option("--rotation-weight", s.loss.rotation_weight, "the rotation loss's weight (the shipped model's 1.0; thesis eq. 4.1: 0.1)")
      ->check(CLI::PositiveNumber);

  auto* ex = app.add_subcommand("export", "write a run's checkpoint as ONNX (checked against libtorch)");
  std::string export_dir, export_out;
  ex->add_option("--run", export_dir, "run folder")->required();
  ex->add_option("--out", export_out, "ONNX file to write")->required();
  double threshold = 0;
  ex->add_option("--threshold", threshold,
                 "the quality threshold the gpnet proposer uses with this model (chosen on validation scenes by "
                 "the thesis's fitness; 0: none recorded, the configuration's inference.nms.threshold)")
      ->check(CLI::Range(0.0, 1.0));
  auto* ev = app.add_subcommand("evaluate", "a model's held-out metrics on a dataset (OpenCV DNN, as graspd runs it)");
  std::string eval_model, eval_data, eval_json;
  int eval_images = 0;
  ev->add_option("--model", eval_model, "ONNX file (graspd-train export)")->required()->check(CLI::ExistingFile);
  ev->add_option("--data", eval_data, "dataset folder it was not trained on (graspd-datagen generate)")->required();
  ev->add_option("--images", eval_images, "at most this many whole images, spread over the scenes (default: all)")
      ->check(CLI::NonNegativeNumber);
  ev->add_option("--json", eval_json, "also write the metrics as JSON");
  CLI11_PARSE(app, argc, argv);

  try {
    setup_logging("train", log_level);
    install_shutdown_handlers();
    if (*ex) return export_run(export_dir, export_out, threshold);
    if (*ev) return evaluate_model(eval_model, eval_data, eval_images, eval_json);
    s.loss.rotation_target = rotation_target == "label" ? RotationTarget::label : RotationTarget::nearest;
    s.crop_rows = crop[0];
    s.crop_cols = crop[1];
    s.arch.stem = widths[0];
    s.arch.c1 = widths[1];
    s.arch.c2 = widths[2];
    s.arch.c3 = widths[3];
    s.arch.d1 = widths[4];
    s.arch.d2 = widths[5];
    if (s.arch.input_conv > 0 && s.arch.input_pool > 1) {
      spdlog::error("--input-conv and --input-pool {} do not combine: each halves the input once", s.arch.input_pool);
      return 1;
    }
    const int multiple = gpnet_size_multiple(s.arch);
    if (s.crop_rows % multiple || s.crop_cols % multiple) {
      spdlog::error("--crop {} {}: both must be multiples of {} with this network", s.crop_rows, s.crop_cols,
                    multiple);
      return 1;
    }
    return run_training(s, run_dir, threads);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
