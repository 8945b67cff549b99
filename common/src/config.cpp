#include "graspd/common/config.hpp"

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <algorithm>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "cyclonedds_xml.hpp"  // generated: kBuiltinCycloneXml
#include "graspd/common/geometry.hpp"
#include "graspd/common/gripper.hpp"

namespace graspd {
namespace {

void require(std::vector<std::string>& errors, bool ok, const std::string& message) {
  if (!ok) errors.push_back(message);
}

/// Reads a section's keys over the defaults, rejecting keys it does not know (typos).
class SectionReader {
 public:
  /// `key` names the section inside `root`; `full_name` is how errors name it ("inference.nms").
  SectionReader(const YAML::Node& root, const std::string& key, const std::string& full_name = "")
      : section_(full_name.empty() ? key : full_name) {
    if (root && root[key] && !root[key].IsNull()) {  // a section with every key commented out is empty
      node_ = root[key];
      if (!node_.IsMap()) throw ConfigError("section '" + section_ + "' must be a map");
    }
  }
  template <class T>
  SectionReader& get(const std::string& key, T& value) {
    known_.insert(key);
    if (node_ && node_[key]) {
      try {
        value = node_[key].as<T>();
      } catch (const YAML::Exception& e) {
        throw ConfigError(section_ + "." + key + ": " + e.msg);
      }
    }
    return *this;
  }
  SectionReader& sub(const std::string& key, const std::function<void(SectionReader&)>& fn) {
    known_.insert(key);
    SectionReader inner(node_, key, section_ + "." + key);
    fn(inner);
    inner.finish();
    return *this;
  }
  void finish() const {
    if (!node_) return;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) throw ConfigError("section '" + section_ + "': a key must be a plain word, not a list or a map");
      const auto key = kv.first.as<std::string>();
      if (!known_.count(key)) throw ConfigError("unknown key '" + section_ + "." + key + "'");
    }
  }

 private:
  std::string section_;
  YAML::Node node_;
  std::set<std::string> known_;
};

template <class T>
void emit(std::ostringstream& s, const char* key, const T& value, bool& first) {
  s << (first ? "" : ", ") << key << ": " << value;
  first = false;
}

/// What is wrong with a list of workers: unknown or repeated names.
std::vector<std::string> worker_list_problems(const std::vector<std::string>& workers) {
  std::vector<std::string> problems;
  const auto& names = ServiceConfig::worker_names();
  std::set<std::string> seen;
  for (const auto& w : workers) {
    if (std::find(names.begin(), names.end(), w) == names.end()) {
      problems.push_back("unknown worker '" + w + "' (the workers are perception, inference and planner)");
    } else if (!seen.insert(w).second) {
      problems.push_back("'" + w + "' is named twice");
    }
  }
  return problems;
}

}  // namespace

std::vector<std::string> GripperConfig::validate() const {
  std::vector<std::string> e;
  require(e, max_opening > 0, "gripper.max_opening must be > 0");
  require(e, pregrasp_opening >= 0 && pregrasp_opening <= max_opening,
          "gripper.pregrasp_opening must be in [0, max_opening] (0 = max_opening)");
  require(e, finger_length > 0 && finger_thickness > 0 && finger_width > 0,
          "gripper finger dimensions must be > 0");
  require(e, fingertip_offset >= 0 && fingertip_offset < finger_length,
          "gripper.fingertip_offset must be in [0, finger_length)");
  require(e, palm_depth > 0 && palm_width > 0, "gripper palm dimensions must be > 0");
  require(e, pregrasp_offset >= 0, "gripper.pregrasp_offset must be >= 0");
  require(e, lift_height >= 0, "gripper.lift_height must be >= 0");
  require(e, close_force > 0, "gripper.close_force must be > 0");
  require(e, min_closed_width >= 0 && min_closed_width < max_opening,
          "gripper.min_closed_width must be in [0, max_opening)");
  return e;
}

std::vector<std::string> PerceptionConfig::validate() const {
  std::vector<std::string> e;
  require(e, min_depth > 0 && max_depth > min_depth, "perception: need 0 < min_depth < max_depth");
  require(e, average_frames >= 1 && average_frames <= 100, "perception.average_frames must be in [1, 100]");
  require(e, average_max_age_s > 0, "perception.average_max_age_s must be > 0");
  require(e, octomap_resolution >= 0.002 && octomap_resolution <= 0.5,
          "perception.octomap_resolution must be in [0.002, 0.5] m");
  require(e, octomap_pixel_stride >= 1 && octomap_pixel_stride <= 32,
          "perception.octomap_pixel_stride must be in [1, 32]");
  require(e, min_image_dimension >= 1 && max_image_dimension >= min_image_dimension,
          "perception: need 1 <= min_image_dimension <= max_image_dimension");
  require(e, map == "frame" || map == "kept", "perception.map must be 'frame' or 'kept' (got '" + map + "')");
  return e;
}

std::vector<std::string> InferenceConfig::validate() const {
  std::vector<std::string> e;
  require(e, proposer == "gpnet" || proposer == "analytic" || proposer == "random",
          "inference.proposer must be 'gpnet', 'analytic' or 'random' (got '" + proposer + "')");
  require(e, gpnet.threshold >= 0 && gpnet.threshold <= 1, "inference.gpnet.threshold must be in [0, 1]");
  require(e, nms.min_distance_px >= 0, "inference.nms.min_distance_px must be >= 0");
  require(e, nms.threshold >= 0 && nms.threshold <= 1, "inference.nms.threshold must be in [0, 1]");
  require(e, nms.max_proposals >= 1, "inference.nms.max_proposals must be >= 1");
  const auto& a = analytic;
  require(e, a.sample_stride_px >= 1, "inference.analytic.sample_stride_px must be >= 1");
  require(e, a.normal_radius_px >= 1, "inference.analytic.normal_radius_px must be >= 1");
  require(e, a.smoothing_px >= 0 && a.smoothing_px <= 31, "inference.analytic.smoothing_px must be in [0, 31]");
  require(e, a.smoothing_depth_sigma > 0, "inference.analytic.smoothing_depth_sigma must be > 0");
  require(e, a.max_depth_jump > 0, "inference.analytic.max_depth_jump must be > 0");
  require(e, a.concavity_tolerance >= 0, "inference.analytic.concavity_tolerance must be >= 0");
  require(e, a.friction_coefficient > 0, "inference.analytic.friction_coefficient must be > 0");
  require(e, a.hinge_rotations >= 1, "inference.analytic.hinge_rotations must be >= 1");
  require(e, a.max_approach_angle_deg > 0 && a.max_approach_angle_deg <= 180,
          "inference.analytic.max_approach_angle_deg must be in (0, 180]");
  require(e, a.min_width >= 0 && a.width_margin >= 0 && a.contact_tolerance >= 0 && a.width_band >= 0,
          "inference.analytic widths and tolerances must be >= 0");
  require(e, a.min_support_points >= 1, "inference.analytic.min_support_points must be >= 1");
  require(e, a.neighbourhood_stride_px >= 1, "inference.analytic.neighbourhood_stride_px must be >= 1");
  require(e, threads >= 1 && threads <= 64, "inference.threads must be in [1, 64]");
  return e;
}

std::vector<std::string> PlannerConfig::validate() const {
  std::vector<std::string> e;
  require(e, collision_margin >= 0, "planner.collision_margin must be >= 0");
  require(e, sweep_step > 0, "planner.sweep_step must be > 0");
  require(e, max_upward_approach_deg >= -90 && max_upward_approach_deg <= 90,
          "planner.max_upward_approach_deg must be in [-90, 90]");
  require(e, unseen_space == "free" || unseen_space == "contact" || unseen_space == "avoid",
          "planner.unseen_space must be 'free' (unseen counts as free), 'contact' (the visible contact must have been "
          "seen) or 'avoid' (the whole approach through seen space)");
  for (auto& m : arm.validate()) e.push_back(std::move(m));
  for (auto& m : scene.validate()) e.push_back(std::move(m));
  return e;
}

std::vector<std::string> SceneConfig::validate() const {
  std::vector<std::string> e;
  const bool three = workspace_min.size() == 3 && workspace_max.size() == 3;
  require(e, three, "planner.scene.workspace_min and workspace_max must each be [x, y, z]");
  if (three) {
    for (size_t i = 0; i < 3; ++i) {
      require(e, workspace_min[i] < workspace_max[i],
              "planner.scene.workspace_min must be below workspace_max on every axis");
    }
  }
  require(e, max_voxels >= 1000, "planner.scene.max_voxels must be >= 1000");
  require(e, max_range > 0, "planner.scene.max_range must be > 0");
  require(e, max_camera_jump > 0, "planner.scene.max_camera_jump must be > 0");
  require(e, self_filter_padding >= 0 && self_filter_padding <= 0.5,
          "planner.scene.self_filter_padding must be in [0, 0.5] m");
  return e;
}

const std::vector<std::string>& ArmPlanningConfig::planners() {
  static const std::vector<std::string> names{"RRTConnect", "RRT", "BiTRRT", "KPIECE1", "LBKPIECE1", "PRM"};
  return names;
}

std::string ArmPlanningConfig::planner_list() {
  std::string out;
  for (const auto& name : planners()) out += (out.empty() ? "" : ", ") + name;
  return out;
}

std::vector<std::string> ArmPlanningConfig::validate() const {
  std::vector<std::string> e;
  require(e, top_k >= 1, "planner.arm.top_k must be >= 1");
  require(e, time_budget_s > 0, "planner.arm.time_budget_s must be > 0");
  require(e, grasp_time_budget_s > 0, "planner.arm.grasp_time_budget_s must be > 0");
  require(e, threads >= 1 && threads <= 64, "planner.arm.threads must be in [1, 64]");
  require(e, std::find(planners().begin(), planners().end(), planner) != planners().end(),
          "planner.arm.planner must be one of " + planner_list());
  require(e, motion_resolution > 0 && motion_resolution <= 0.05, "planner.arm.motion_resolution must be in (0, 0.05] m");
  require(e, cartesian_step > 0 && cartesian_step <= 0.05, "planner.arm.cartesian_step must be in (0, 0.05] m");
  require(e, joint_state_max_age_s > 0, "planner.arm.joint_state_max_age_s must be > 0");
  require(e, turn_step_deg >= 0 && turn_step_deg <= 180, "planner.arm.turn_step_deg must be in [0, 180] (0: no turns)");
  require(e, max_turn_deg >= 0 && max_turn_deg <= 180, "planner.arm.max_turn_deg must be in [0, 180]");
  require(e, turn_ik_attempts >= 1 && turn_ik_attempts <= 50, "planner.arm.turn_ik_attempts must be in [1, 50]");
  require(e, unseen_space == "obstacle" || unseen_space == "free",
          "planner.arm.unseen_space must be 'obstacle' (the arm moves through space seen free) or 'free'");
  require(e, self_padding >= 0 && self_padding <= 0.5, "planner.arm.self_padding must be in [0, 0.5] m");
  require(e, shoulder_space >= 0 && shoulder_space <= 1.0, "planner.arm.shoulder_space must be in [0, 1] m");
  return e;
}

std::vector<std::string> ServiceConfig::validate() const {
  std::vector<std::string> e;
  require(e, request_timeout_s > 0, "service.request_timeout_s must be > 0");
  require(e, heartbeat_period_s > 0 && heartbeat_timeout_s > 2 * heartbeat_period_s,
          "service: need heartbeat_timeout_s > 2 * heartbeat_period_s > 0");
  require(e, restart_backoff_initial_s > 0 && restart_backoff_max_s >= restart_backoff_initial_s,
          "service: need 0 < restart_backoff_initial_s <= restart_backoff_max_s");
  require(e, stable_after_s > 0, "service.stable_after_s must be > 0");
  require(e, status_period_s > 0, "service.status_period_s must be > 0");
  require(e, max_in_flight >= 1, "service.max_in_flight must be >= 1");
  require(e, pipeline_depth >= 1 && pipeline_depth <= max_in_flight,
          "service.pipeline_depth must be >= 1 and <= service.max_in_flight");
  require(e, result_history >= 0, "service.result_history must be >= 0 (0 = keep all)");
  require(e, startup_timeout_s >= heartbeat_timeout_s, "service.startup_timeout_s must be >= heartbeat_timeout_s");
  require(e, error_log_period_s >= 0, "service.error_log_period_s must be >= 0");
  for (const auto& problem : worker_list_problems(workers)) e.push_back("service.workers: " + problem);
  require(e, inference_workers >= 1 && inference_workers <= 16, "service.inference_workers must be in [1, 16]");
  return e;
}

const std::vector<std::string>& ServiceConfig::worker_names() {
  static const std::vector<std::string> names{"perception", "inference", "planner"};
  return names;
}

std::vector<std::string> parse_worker_list(const std::string& text) {
  std::vector<std::string> out;
  std::string trimmed = text;
  trimmed.erase(std::remove_if(trimmed.begin(), trimmed.end(), [](unsigned char c) { return std::isspace(c); }),
                trimmed.end());
  if (trimmed.empty() || trimmed == "none") return out;
  std::stringstream items(trimmed);
  for (std::string item; std::getline(items, item, ',');) {
    if (item.empty()) throw ConfigError("--workers '" + text + "': an empty name between commas");
    out.push_back(item);
  }
  const auto problems = worker_list_problems(out);
  if (!problems.empty()) throw ConfigError("--workers '" + text + "': " + problems.front());
  return out;
}

namespace {
bool valid_ros_name(const std::string& name) {
  if (name.empty() || name.back() == '/' || name.find("//") != std::string::npos) return false;
  for (char ch : name) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '/')) return false;
  }
  return !std::isdigit(static_cast<unsigned char>(name[name[0] == '/' ? 1 : 0]));
}
}  // namespace

std::vector<std::string> Ros2Config::validate() const {
  std::vector<std::string> e;
  for (const auto& [key, name] : {std::pair<const char*, const std::string&>{"image_topic", image_topic},
                                  {"camera_info_topic", camera_info_topic},
                                  {"poses_topic", poses_topic},
                                  {"grasps_topic", grasps_topic},
                                  {"joint_states_topic", joint_states_topic},
                                  {"arm_plans_topic", arm_plans_topic}}) {
    require(e, valid_ros_name(name),
            std::string("ros2.") + key + " must be a ROS 2 topic name such as /camera/depth/image_rect_raw (got '" +
                name + "')");
  }
  require(e, !base_frame.empty(), "ros2.base_frame must not be empty");
  require(e, T_base_camera.empty() || T_base_camera.size() == 16,
          "ros2.T_base_camera must have 16 values (row-major 4x4) or be empty (use TF)");
  if (T_base_camera.size() == 16) {
    const Eigen::Matrix4d m = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(T_base_camera.data());
    if (auto why = rigid_transform_error(m)) e.push_back("ros2.T_base_camera is not a rigid transform: " + *why);
  }
  require(e, pair_tolerance_s >= 0, "ros2.pair_tolerance_s must be >= 0");
  require(e, tf_tolerance_s >= 0, "ros2.tf_tolerance_s must be >= 0");
  require(e, tf_cache_s > 0, "ros2.tf_cache_s must be > 0");
  require(e, wait_s >= 0, "ros2.wait_s must be >= 0");
  require(e, max_in_flight >= 1, "ros2.max_in_flight must be >= 1");
  require(e, log_period_s >= 0, "ros2.log_period_s must be >= 0");
  return e;
}

std::vector<std::string> Config::validate() const {
  std::vector<std::string> all;
  for (auto part : {gripper.validate(), perception.validate(), inference.validate(),
                    planner.validate(), service.validate(), ros2.validate()}) {
    all.insert(all.end(), part.begin(), part.end());
  }
  return all;
}

std::string Config::dds_xml() const {
  if (dds.config_file.empty()) {
    // CYCLONEDDS_URI, when set, is Cyclone's own way to configure a process: let it through.
    const char* uri = std::getenv("CYCLONEDDS_URI");
    return uri && *uri ? std::string() : std::string(kBuiltinCycloneXml);
  }
  std::ifstream in(dds.config_file);
  if (!in) throw ConfigError("dds.config_file: cannot read '" + dds.config_file + "'");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Config::summary() const {
  std::ostringstream s;
  bool f = true;
  s << "{dds: {config_file: '" << dds.config_file << "'}, gripper: {";
  emit(s, "max_opening", gripper.max_opening, f);
  emit(s, "pregrasp_opening", approach_opening(gripper), f);
  emit(s, "finger_length", gripper.finger_length, f);
  emit(s, "pregrasp_offset", gripper.pregrasp_offset, f);
  emit(s, "close_force", gripper.close_force, f);
  s << "}, perception: {";
  f = true;
  emit(s, "depth_range", "[" + std::to_string(perception.min_depth) + ", " +
                             std::to_string(perception.max_depth) + "]", f);
  emit(s, "average_frames", perception.average_frames, f);
  emit(s, "octomap_resolution", perception.octomap_resolution, f);
  emit(s, "map", perception.map, f);
  s << "}, inference: {";
  f = true;
  emit(s, "proposer", inference.proposer, f);
  if (inference.proposer == "gpnet") {
    emit(s, "gpnet_model", inference.gpnet.model.empty() ? std::string("(shipped)") : inference.gpnet.model, f);
    emit(s, "gpnet_threshold", inference.gpnet.threshold, f);
  }
  emit(s, "nms_min_distance_px", inference.nms.min_distance_px, f);
  emit(s, "nms_threshold", inference.nms.threshold, f);
  emit(s, "max_proposals", inference.nms.max_proposals, f);
  emit(s, "threads", inference.threads, f);
  s << "}, planner: {";
  f = true;
  emit(s, "collision_margin", planner.collision_margin, f);
  emit(s, "max_upward_approach_deg", planner.max_upward_approach_deg, f);
  emit(s, "unseen_space", planner.unseen_space, f);
  emit(s, "arm", planner.arm.enabled ? "true" : "false", f);
  if (perception.map == "kept") {
    emit(s, "scene_max_voxels", planner.scene.max_voxels, f);
    emit(s, "scene_max_range", planner.scene.max_range, f);
    emit(s, "scene_max_camera_jump", planner.scene.max_camera_jump, f);
  }
  if (planner.arm.enabled) {
    if (planner.scene.self_filter) {
      emit(s, "self_filter_padding", planner.scene.self_filter_padding, f);
    } else {
      emit(s, "self_filter", "off", f);
    }
    emit(s, "arm_robot", planner.arm.robot.empty() ? std::string("(shipped)") : planner.arm.robot, f);
    emit(s, "arm_top_k", planner.arm.top_k, f);
    emit(s, "arm_time_budget_s", planner.arm.time_budget_s, f);
    emit(s, "arm_planner", planner.arm.planner, f);
    std::ostringstream turns;
    turns << planner.arm.turn_step_deg << " deg steps to " << planner.arm.max_turn_deg << " deg"
          << (planner.arm.flip ? " and flipped" : "");
    emit(s, "arm_turns", turns.str(), f);
  }
  s << "}, service: {";
  f = true;
  emit(s, "request_timeout_s", service.request_timeout_s, f);
  emit(s, "heartbeat_timeout_s", service.heartbeat_timeout_s, f);
  emit(s, "max_in_flight", service.max_in_flight, f);
  emit(s, "pipeline_depth", service.pipeline_depth, f);
  emit(s, "result_history", service.result_history, f);
  if (service.workers != ServiceConfig::worker_names()) {
    std::string local;
    for (const auto& w : service.workers) local += (local.empty() ? "" : ",") + w;
    emit(s, "workers", local.empty() ? std::string("none") : local, f);
  }
  if (service.inference_workers != 1) emit(s, "inference_workers", service.inference_workers, f);
  s << "}, ros2: {";
  f = true;
  emit(s, "enabled", ros2.enabled ? "true" : "false", f);
  if (ros2.enabled) {
    emit(s, "image_topic", ros2.image_topic, f);
    emit(s, "camera_info_topic", ros2.camera_info_topic, f);
    emit(s, "poses_topic", ros2.poses_topic, f);
    emit(s, "base_frame", ros2.base_frame, f);
    emit(s, "transform", ros2.T_base_camera.empty() ? "tf" : "static", f);
  }
  s << "}}";
  return s.str();
}

Config load_config(const std::string& path) {
  Config c;
  if (!path.empty()) {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::Exception& e) {
      throw ConfigError("cannot read config '" + path + "': " + e.msg);
    }
    if (root && !root.IsNull() && !root.IsMap()) throw ConfigError("config '" + path + "' must be a YAML map");
    const std::set<std::string> sections{"dds", "gripper", "perception", "inference", "planner", "service", "ros2"};
    for (const auto& kv : root) {
      // A key that is a list or a map ("[a]: 1") has no name: as<std::string>() would throw past
      // every handler (the fuzzer found it).
      if (!kv.first.IsScalar()) {
        throw ConfigError("config '" + path + "': a section name must be a plain word, not a list or a map");
      }
      if (!sections.count(kv.first.as<std::string>())) {
        throw ConfigError("config '" + path + "': unknown section '" + kv.first.as<std::string>() + "'");
      }
    }
    try {
      SectionReader(root, "dds").get("config_file", c.dds.config_file).finish();
      auto& g = c.gripper;
      SectionReader(root, "gripper")
          .get("max_opening", g.max_opening).get("pregrasp_opening", g.pregrasp_opening)
          .get("finger_length", g.finger_length)
          .get("finger_thickness", g.finger_thickness).get("finger_width", g.finger_width)
          .get("fingertip_offset", g.fingertip_offset).get("palm_depth", g.palm_depth)
          .get("palm_width", g.palm_width).get("pregrasp_offset", g.pregrasp_offset)
          .get("lift_height", g.lift_height).get("close_force", g.close_force)
          .get("min_closed_width", g.min_closed_width).finish();
      auto& p = c.perception;
      SectionReader(root, "perception")
          .get("min_depth", p.min_depth).get("max_depth", p.max_depth)
          .get("average_frames", p.average_frames).get("average_max_age_s", p.average_max_age_s)
          .get("octomap_resolution", p.octomap_resolution)
          .get("octomap_pixel_stride", p.octomap_pixel_stride).get("map", p.map)
          .get("max_image_dimension", p.max_image_dimension)
          .get("min_image_dimension", p.min_image_dimension).finish();
      auto& i = c.inference;
      SectionReader(root, "inference")
          .get("proposer", i.proposer).get("threads", i.threads).get("random_seed", i.random_seed)
          .sub("nms", [&](SectionReader& r) {
            r.get("min_distance_px", i.nms.min_distance_px).get("threshold", i.nms.threshold)
                .get("max_proposals", i.nms.max_proposals);
          })
          .sub("gpnet", [&](SectionReader& r) { r.get("model", i.gpnet.model).get("threshold", i.gpnet.threshold); })
          .sub("analytic", [&](SectionReader& r) {
            auto& a = i.analytic;
            r.get("sample_stride_px", a.sample_stride_px).get("normal_radius_px", a.normal_radius_px)
                .get("smoothing_px", a.smoothing_px).get("smoothing_depth_sigma", a.smoothing_depth_sigma)
                .get("max_depth_jump", a.max_depth_jump)
                .get("concavity_tolerance", a.concavity_tolerance)
                .get("friction_coefficient", a.friction_coefficient)
                .get("hinge_rotations", a.hinge_rotations)
                .get("max_approach_angle_deg", a.max_approach_angle_deg)
                .get("min_width", a.min_width).get("width_margin", a.width_margin).get("width_band", a.width_band)
                .get("contact_tolerance", a.contact_tolerance)
                .get("min_support_points", a.min_support_points)
                .get("neighbourhood_stride_px", a.neighbourhood_stride_px);
          })
          .finish();
      auto& pl = c.planner;
      SectionReader(root, "planner")
          .get("collision_margin", pl.collision_margin).get("sweep_step", pl.sweep_step)
          .get("max_upward_approach_deg", pl.max_upward_approach_deg)
          .get("publish_colliding", pl.publish_colliding).get("unseen_space", pl.unseen_space)
          .sub("arm",
               [&](SectionReader& a) {
                 auto& arm = pl.arm;
                 a.get("enabled", arm.enabled).get("robot", arm.robot).get("top_k", arm.top_k)
                     .get("time_budget_s", arm.time_budget_s).get("grasp_time_budget_s", arm.grasp_time_budget_s)
                     .get("threads", arm.threads).get("planner", arm.planner)
                     .get("motion_resolution", arm.motion_resolution).get("cartesian_step", arm.cartesian_step)
                     .get("joint_state_max_age_s", arm.joint_state_max_age_s)
                     .get("turn_step_deg", arm.turn_step_deg).get("max_turn_deg", arm.max_turn_deg)
                     .get("flip", arm.flip).get("turn_ik_attempts", arm.turn_ik_attempts)
                     .get("unseen_space", arm.unseen_space).get("self_padding", arm.self_padding)
                     .get("shoulder_space", arm.shoulder_space);
               })
          .sub("scene",
               [&](SectionReader& r) {
                 auto& sc = pl.scene;
                 r.get("workspace_min", sc.workspace_min).get("workspace_max", sc.workspace_max)
                     .get("max_voxels", sc.max_voxels).get("max_range", sc.max_range)
                     .get("max_camera_jump", sc.max_camera_jump).get("self_filter", sc.self_filter)
                     .get("self_filter_padding", sc.self_filter_padding);
               })
          .finish();
      auto& s = c.service;
      SectionReader(root, "service")
          .get("request_timeout_s", s.request_timeout_s).get("heartbeat_period_s", s.heartbeat_period_s)
          .get("heartbeat_timeout_s", s.heartbeat_timeout_s)
          .get("restart_backoff_initial_s", s.restart_backoff_initial_s)
          .get("restart_backoff_max_s", s.restart_backoff_max_s)
          .get("stable_after_s", s.stable_after_s).get("status_period_s", s.status_period_s)
          .get("max_in_flight", s.max_in_flight).get("pipeline_depth", s.pipeline_depth)
          .get("result_history", s.result_history)
          .get("startup_timeout_s", s.startup_timeout_s).get("error_log_period_s", s.error_log_period_s)
          .get("workers", s.workers).get("inference_workers", s.inference_workers).finish();
      auto& r = c.ros2;
      SectionReader(root, "ros2")
          .get("enabled", r.enabled).get("image_topic", r.image_topic).get("joint_states_topic", r.joint_states_topic)
          .get("camera_info_topic", r.camera_info_topic).get("poses_topic", r.poses_topic)
          .get("grasps_topic", r.grasps_topic).get("arm_plans_topic", r.arm_plans_topic)
          .get("base_frame", r.base_frame)
          .get("camera_frame", r.camera_frame).get("T_base_camera", r.T_base_camera)
          .get("pair_tolerance_s", r.pair_tolerance_s).get("tf_tolerance_s", r.tf_tolerance_s)
          .get("tf_cache_s", r.tf_cache_s).get("wait_s", r.wait_s)
          .get("max_in_flight", r.max_in_flight).get("log_period_s", r.log_period_s).finish();
    } catch (const ConfigError& e) {
      throw ConfigError("config '" + path + "': " + e.what());
    }
  }
  const auto errors = c.validate();
  if (!errors.empty()) {
    std::string msg = "invalid configuration" + (path.empty() ? std::string() : " '" + path + "'") + ":";
    for (const auto& e : errors) msg += "\n  - " + e;
    throw ConfigError(msg);
  }
  return c;
}

}  // namespace graspd
