#include "graspd/datagen/dataset.hpp"

#include <chrono>
#include <filesystem>
#include <functional>
#include <random>
#include <stdexcept>

#include "graspd/formats/files.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::datagen {

using nlohmann::json;

namespace {

/// splitmix64: decorrelates the seeds of neighbouring scenes and images.
uint64_t mix(uint64_t a, uint64_t b) {
  uint64_t z = a + 0x9e3779b97f4a7c15ULL * (b + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

json gripper_to_json(const GripperConfig& g) {
  return {{"max_opening", g.max_opening},       {"pregrasp_opening", g.pregrasp_opening},
          {"finger_length", g.finger_length},   {"finger_thickness", g.finger_thickness},
          {"finger_width", g.finger_width},     {"fingertip_offset", g.fingertip_offset},
          {"palm_depth", g.palm_depth},         {"palm_width", g.palm_width},
          {"pregrasp_offset", g.pregrasp_offset}, {"lift_height", g.lift_height},
          {"close_force", g.close_force},       {"min_closed_width", g.min_closed_width}};
}

GripperConfig gripper_from_json(const json& j) {
  GripperConfig g;
  for (auto [key, field] : std::initializer_list<std::pair<const char*, double*>>{
           {"max_opening", &g.max_opening},         {"pregrasp_opening", &g.pregrasp_opening},
           {"finger_length", &g.finger_length},     {"finger_thickness", &g.finger_thickness},
           {"finger_width", &g.finger_width},       {"fingertip_offset", &g.fingertip_offset},
           {"palm_depth", &g.palm_depth},           {"palm_width", &g.palm_width},
           {"pregrasp_offset", &g.pregrasp_offset}, {"lift_height", &g.lift_height},
           {"close_force", &g.close_force},         {"min_closed_width", &g.min_closed_width}}) {
    *field = j.value(key, *field);
  }
  return g;
}

/// The labels of one image as stored: its positive pixels listed.
ImageRecord to_record(const cv::Mat1f& depth, const ImageLabels& labels) {
  ImageRecord r{depth, labels.label, {}};
  for (int v = 0; v < labels.label.rows; ++v)
    for (int u = 0; u < labels.label.cols; ++u) {
      if (labels.label(v, u) != static_cast<uint8_t>(PixelLabel::Positive)) continue;
      const cv::Vec4f& q = labels.orientation(v, u);
      const cv::Vec4f& t = labels.turn0(v, u);
      r.positives.push_back({static_cast<float>(u), static_cast<float>(v), q[0], q[1], q[2], q[3], labels.width(v, u),
                             labels.quality(v, u), t[0], t[1], t[2], t[3],
                             static_cast<uint32_t>(labels.clear_turns(v, u)), static_cast<uint32_t>(labels.turns)});
    }
  return r;
}

}  // namespace

std::vector<std::string> DatasetConfig::validate() const {
  std::vector<std::string> errors = labels.validate();
  if (!(domestic_share >= 0 && domestic_share <= 1)) errors.push_back("domestic_share must be in [0, 1]");
  if (min_objects < 1 || max_objects < min_objects || max_objects > 20) {
    errors.push_back("objects per tabletop scene must be 1 <= min <= max <= 20");
  }
  if (images_per_scene < 1) errors.push_back("images_per_scene must be >= 1");
  if (!(min_camera_distance > 0 && max_camera_distance >= min_camera_distance)) {
    errors.push_back("camera distances must be 0 < min <= max");
  }
  if (!(max_camera_phi_deg >= 0 && max_camera_phi_deg <= 90)) errors.push_back("max_camera_phi_deg must be in [0, 90]");
  if (!(image.min_depth > 0 && image.max_depth > image.min_depth)) errors.push_back("depth range must be 0 < min < max");
  if (!noise.validate()) errors.push_back("noise: invalid DepthNoiseConfig");
  return errors;
}

json to_json(const DatasetConfig& c) {
  return {{"seed", c.seed},
          {"domestic_share", c.domestic_share},
          {"objects", {c.min_objects, c.max_objects}},
          {"images_per_scene", c.images_per_scene},
          {"camera", {{"min_distance", c.min_camera_distance}, {"max_distance", c.max_camera_distance},
                      {"max_phi_deg", c.max_camera_phi_deg}}},
          {"object_set", c.object_set},
          {"training_shapes", c.training_shapes},
          {"object_scaling", sim::to_string(c.object_scaling)},
          {"gripper", gripper_to_json(c.gripper)},
          {"labels", {{"max_grasps_per_object", c.labels.antipodal.max_grasps}, {"friction", c.labels.antipodal.friction},
                      {"min_quality", c.labels.antipodal.min_quality}, {"rotations", c.labels.rotations},
                      {"physics_share", c.labels.physics_share}}},
          {"image", {{"max_aliasing", c.image.max_aliasing}, {"min_depth", c.image.min_depth},
                     {"max_depth", c.image.max_depth}}}};
}

DatasetConfig dataset_config_from_json(const json& j) {
  DatasetConfig c;
  c.seed = j.value("seed", c.seed);
  c.domestic_share = j.value("domestic_share", c.domestic_share);
  if (j.contains("objects")) {
    c.min_objects = j.at("objects").at(0).get<int>();
    c.max_objects = j.at("objects").at(1).get<int>();
  }
  c.images_per_scene = j.value("images_per_scene", c.images_per_scene);
  const json camera = j.value("camera", json::object());
  c.min_camera_distance = camera.value("min_distance", c.min_camera_distance);
  c.max_camera_distance = camera.value("max_distance", c.max_camera_distance);
  c.max_camera_phi_deg = camera.value("max_phi_deg", c.max_camera_phi_deg);
  c.object_set = j.value("object_set", c.object_set);
  c.training_shapes = j.value("training_shapes", false);  // datasets before them had none
  c.object_scaling = sim::parse_object_scaling(j.value("object_scaling", std::string("none")));
  c.gripper = gripper_from_json(j.value("gripper", json::object()));
  const json labels = j.value("labels", json::object());
  c.labels.antipodal.max_grasps = labels.value("max_grasps_per_object", c.labels.antipodal.max_grasps);
  c.labels.antipodal.friction = labels.value("friction", c.labels.antipodal.friction);
  c.labels.antipodal.min_quality = labels.value("min_quality", c.labels.antipodal.min_quality);
  c.labels.rotations = labels.value("rotations", c.labels.rotations);
  c.labels.physics_share = labels.value("physics_share", c.labels.physics_share);
  const json image = j.value("image", json::object());
  c.image.max_aliasing = image.value("max_aliasing", c.image.max_aliasing);
  c.image.min_depth = image.value("min_depth", c.image.min_depth);
  c.image.max_depth = image.value("max_depth", c.image.max_depth);
  return c;
}

json SceneSummary::to_json() const {
  return {{"index", index},
          {"kind", kind},
          {"objects", objects},
          {"grasps", grasps},
          {"positive_grasps", positive_grasps},
          {"physics", {{"positives", physics.positives}, {"positives_lifted", physics.positives_lifted},
                       {"negatives", physics.negatives}, {"negatives_lifted", physics.negatives_lifted},
                       {"overruns", physics.overruns}}},
          {"images", images},
          {"positive_pixels", positive_pixels},
          {"negative_pixels", negative_pixels},
          {"seconds", {{"scene", scene_s}, {"grasps", grasps_s}, {"physics", physics_s}, {"images", images_s}}}};
}

ScenePlan plan_scene(const DatasetConfig& config, int index) {
  ScenePlan p;
  p.seed = mix(config.seed, static_cast<uint64_t>(index));
  std::mt19937_64 rng(mix(p.seed, 2));
  p.domestic = std::bernoulli_distribution(config.domestic_share)(rng);
  return p;
}

SceneSummary SceneSummary::from_json(const json& j) {
  SceneSummary s;
  s.index = j.at("index").get<int>();
  s.kind = j.at("kind").get<std::string>();
  s.objects = j.at("objects").get<int>();
  s.grasps = j.at("grasps").get<int>();
  s.positive_grasps = j.at("positive_grasps").get<int>();
  const json& p = j.at("physics");
  s.physics.positives = p.at("positives").get<int>();
  s.physics.positives_lifted = p.at("positives_lifted").get<int>();
  s.physics.negatives = p.at("negatives").get<int>();
  s.physics.negatives_lifted = p.at("negatives_lifted").get<int>();
  s.physics.overruns = p.at("overruns").get<int>();
  s.images = j.at("images").get<int>();
  s.positive_pixels = j.at("positive_pixels").get<long>();
  s.negative_pixels = j.at("negative_pixels").get<long>();
  const json& t = j.at("seconds");
  s.scene_s = t.at("scene").get<double>();
  s.grasps_s = t.at("grasps").get<double>();
  s.physics_s = t.at("physics").get<double>();
  s.images_s = t.at("images").get<double>();
  return s;
}

std::optional<SceneSummary> generate_scene(const DatasetConfig& cfg, const sim::ObjectCatalog* catalog, int index,
                                           const std::string& dir, const std::function<bool()>& stop) {
  const auto stopped = [&] { return stop && stop(); };
  if (const auto errors = cfg.validate(); !errors.empty()) {
    throw std::invalid_argument("dataset config: " + errors.front());
  }
  const auto t0 = std::chrono::steady_clock::now();
  const ScenePlan plan = plan_scene(cfg, index);
  const uint64_t seed = plan.seed;
  // The generator's own draws (object count, cameras) come from a stream of their own: the
  // scene builders seed theirs with `seed`, and sharing it would tie their first draw (the
  // furniture type) to the choice of a domestic scene.
  std::mt19937_64 rng(mix(seed, 1));
  sim::PlacementOptions placement;
  sim::ObjectCatalogConfig procedural;
  procedural.training_shapes = cfg.training_shapes;
  const sim::ObjectCatalog training_catalog = sim::ObjectCatalog::procedural(procedural);
  placement.catalog = catalog != nullptr ? catalog : &training_catalog;

  SceneSummary out;
  out.index = index;
  sim::TabletopScene tabletop;
  sim::DomesticScene domestic;
  const std::vector<sim::SceneObject>* objects = nullptr;
  sim::RayCastScene rays;
  SceneLabels labels;
  std::function<Eigen::Isometry3d()> next_camera;
  if (plan.domestic) {
    domestic = sim::make_domestic_scene(seed, placement);
    out.scene_s = seconds_since(t0);
    out.kind = domestic.furniture.kind;
    objects = &domestic.objects;
    rays = domestic.ray_cast_scene();
    labels = label_scene(domestic, cfg.gripper, cfg.labels, seed, stop);
    next_camera = [&] {  // a robot at the furniture, looking at one of its support surfaces
      const auto& supports = domestic.furniture.supports;
      const size_t k = std::uniform_int_distribution<size_t>(0, supports.size() - 1)(rng);
      return sim::robot_camera_pose(domestic.furniture, supports[k], rng);
    };
  } else {
    const int n = std::uniform_int_distribution<int>(cfg.min_objects, cfg.max_objects)(rng);
    tabletop = sim::make_tabletop_scene(n, seed, placement);
    out.scene_s = seconds_since(t0);
    out.kind = "tabletop";
    objects = &tabletop.objects;
    rays = tabletop.ray_cast_scene();
    labels = label_scene(tabletop, cfg.gripper, cfg.labels, seed, stop);
    next_camera = [&] {  // GP-net's sphere (thesis §4.3)
      std::uniform_real_distribution<double> d(cfg.min_camera_distance, cfg.max_camera_distance),
          phi(0, cfg.max_camera_phi_deg * M_PI / 180), theta(0, 2 * M_PI);
      const double dd = d(rng), pp = phi(rng);
      return sim::camera_on_sphere(tabletop.workspace_centre, dd, pp, theta(rng));
    };
  }
  out.objects = static_cast<int>(objects->size());
  out.grasps = static_cast<int>(labels.grasps.size());
  out.positive_grasps = labels.positives();
  out.physics = labels.physics;
  out.grasps_s = labels.grasps_s;
  out.physics_s = labels.physics_s;
  if (stopped()) return std::nullopt;

  const auto t1 = std::chrono::steady_clock::now();
  const std::string folder = scene_dir(dir, index);
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw std::runtime_error("cannot create '" + folder + "': " + ec.message());
  const PinholeCamera camera = sim::thesis_camera();
  json images = json::array();
  for (int i = 0; i < cfg.images_per_scene; ++i) {
    if (stopped()) return std::nullopt;
    const Eigen::Isometry3d T = next_camera();
    const sim::DepthImage clean = rays.render(camera, T);
    // The labels see the depth exactly as it is stored (millimetres).
    const cv::Mat1f noisy = sim::add_depth_noise(clean.depth, camera.fx, cfg.noise, mix(seed, 1000 + i));
    const cv::Mat1f stored = formats::depth_in_metres(formats::depth_to_millimetres(noisy), 0.001);
    const ImageLabels il =
        project_labels(labels, *objects, rays, clean, stored, camera, T, cfg.labels.rotations, cfg.image);
    const ImageRecord record = to_record(stored, il);
    if (auto w = write_image(folder, i, record); !w) throw std::runtime_error(w.error());
    const long negatives = cv::countNonZero(il.label == static_cast<uint8_t>(PixelLabel::Negative));
    out.positive_pixels += il.positives;
    out.negative_pixels += negatives;
    images.push_back({{"T_world_camera", pose_to_json(T)},
                      {"positive_pixels", il.positives},
                      {"negative_pixels", negatives},
                      {"visible_grasps", il.visible}});
  }
  out.images = cfg.images_per_scene;
  out.images_s = seconds_since(t1);

  json scene = out.to_json();
  scene["seed"] = seed;
  json object_list = json::array();
  for (const auto& o : *objects) {
    object_list.push_back({{"id", o.id}, {"shape", o.shape}, {"T_world_object", pose_to_json(o.T_world_object.cast<double>())}});
  }
  scene["object_list"] = object_list;
  scene["image_list"] = images;
  if (auto w = write_scene_json(folder, scene); !w) throw std::runtime_error(w.error());
  return out;
}

ImageLabels to_image_labels(const ImageRecord& r) {
  ImageLabels l;
  l.label = r.label.clone();
  l.orientation = cv::Mat4f(r.label.size(), cv::Vec4f(0, 0, 0, 0));
  l.width = cv::Mat1f(r.label.size(), 0.0f);
  l.quality = cv::Mat1f(r.label.size(), 0.0f);
  l.turn0 = cv::Mat4f(r.label.size(), cv::Vec4f(0, 0, 0, 0));
  l.clear_turns = cv::Mat1i(r.label.size(), 0);
  for (const PositivePixel& p : r.positives) {
    const int u = static_cast<int>(p.u), v = static_cast<int>(p.v);
    l.orientation(v, u) = cv::Vec4f(p.qw, p.qx, p.qy, p.qz);
    l.turn0(v, u) = cv::Vec4f(p.turn0_w, p.turn0_x, p.turn0_y, p.turn0_z);
    l.clear_turns(v, u) = static_cast<int32_t>(p.clear_turns);
    l.turns = static_cast<int>(p.turns);
    l.width(v, u) = p.width;
    l.quality(v, u) = p.quality;
  }
  l.positives = static_cast<int>(r.positives.size());
  return l;
}

}  // namespace graspd::datagen
