#include "graspd/formats/files.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace graspd::formats {

using nlohmann::json;

tl::expected<void, std::string> make_output_dir(const std::string& dir) {
  if (dir.empty()) return {};
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return tl::unexpected("cannot create the folder '" + dir + "': " + ec.message());
  if (!std::filesystem::is_directory(dir, ec)) return tl::unexpected("'" + dir + "' exists and is not a folder");
  return {};
}

tl::expected<void, std::string> make_parent_dir(const std::string& file) {
  const auto parent = std::filesystem::path(file).parent_path();
  return parent.empty() ? tl::expected<void, std::string>{} : make_output_dir(parent.string());
}

tl::expected<cv::Mat, std::string> read_depth_image(const std::string& path) {
  cv::Mat img = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  if (img.empty()) return tl::unexpected("cannot read depth image '" + path + "'");
  if (img.channels() != 1) {
    return tl::unexpected("depth image '" + path + "' has " + std::to_string(img.channels()) +
                          " channels; expected one (16-bit PNG in mm or float TIFF in m)");
  }
  if (img.type() != CV_16UC1 && img.type() != CV_32FC1) {
    return tl::unexpected("depth image '" + path + "' is neither 16-bit unsigned nor 32-bit float");
  }
  return img;
}

cv::Mat1w depth_to_millimetres(const cv::Mat1f& depth_m) {
  cv::Mat1w mm(depth_m.size());
  for (int r = 0; r < depth_m.rows; ++r)
    for (int c = 0; c < depth_m.cols; ++c) {
      const float z = depth_m(r, c);
      mm(r, c) = std::isfinite(z) && z > 0 ? static_cast<uint16_t>(std::min(65535.0f, std::round(z * 1000.0f))) : 0;
    }
  return mm;
}

bool write_depth_png(const std::string& path, const cv::Mat1f& depth_m) {
  return cv::imwrite(path, depth_to_millimetres(depth_m));
}

namespace {
/// An image dimension of the camera JSON: a whole number of pixels an int holds (nlohmann's
/// get<int>() of 1e96 is undefined behaviour; the fuzzer found it).
std::optional<int> pixels(const json& j, const char* key) {
  const json& v = j.at(key);
  if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > 1000000) return std::nullopt;
  return static_cast<int>(v.get<int64_t>());
}
}  // namespace

tl::expected<CameraInfo, std::string> read_camera_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return tl::unexpected("cannot read camera file '" + path + "'");
  json j;
  try {
    in >> j;
    CameraInfo c;
    const auto width = pixels(j, "width"), height = pixels(j, "height");
    if (!width || !height) {
      return tl::unexpected("camera file '" + path + "': width and height must be whole numbers of pixels (0 to 1000000)");
    }
    c.width = *width;
    c.height = *height;
    const auto k = j.at("K").get<std::vector<double>>();
    if (k.size() != 9) return tl::unexpected("camera file '" + path + "': K must have 9 values (row-major 3x3)");
    std::copy(k.begin(), k.end(), c.k.begin());
    if (j.contains("D")) c.d = j.at("D").get<std::vector<double>>();
    if (j.contains("distortion_model")) c.distortion_model = j.at("distortion_model").get<std::string>();
    if (j.contains("depth_unit")) c.depth_unit = j.at("depth_unit").get<double>();
    if (j.contains("T_base_camera")) {
      const auto T = j.at("T_base_camera").get<std::vector<std::vector<double>>>();
      if (T.size() != 4) return tl::unexpected("camera file '" + path + "': T_base_camera must be 4x4");
      Eigen::Matrix4d m;
      for (int r = 0; r < 4; ++r) {
        if (T[r].size() != 4) return tl::unexpected("camera file '" + path + "': T_base_camera must be 4x4");
        for (int col = 0; col < 4; ++col) m(r, col) = T[r][col];
      }
      c.T_base_camera.matrix() = m;  // validated by the service, which names the problem
    }
    return c;
  } catch (const json::exception& e) {
    return tl::unexpected("camera file '" + path + "': " + e.what());
  }
}

json camera_to_json(const CameraInfo& c) {
  json T = json::array();
  for (int r = 0; r < 4; ++r) T.push_back({c.T_base_camera(r, 0), c.T_base_camera(r, 1), c.T_base_camera(r, 2), c.T_base_camera(r, 3)});
  return {{"width", c.width}, {"height", c.height}, {"K", c.k}, {"D", c.d}, {"distortion_model", c.distortion_model},
          {"depth_unit", c.depth_unit}, {"T_base_camera", T}};
}

namespace {
json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
json quat_wxyz(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return {q.w(), q.x(), q.y(), q.z()};
}
}  // namespace

json result_to_json(const Result& r) {
  json grasps = json::array();
  for (size_t i = 0; i < r.grasps.size(); ++i) {
    const GraspProposal& g = r.grasps[i];
    grasps.push_back({{"position", vec3(g.T_base_grasp.translation())},
                      {"orientation", quat_wxyz(g.T_base_grasp.linear())},
                      {"width", g.width},
                      {"confidence", g.confidence},
                      {"contact", vec3(g.contact_base)},
                      {"pixel", {g.u, g.v}},
                      {"position_camera", vec3(g.T_camera_grasp.translation())},
                      {"orientation_camera", quat_wxyz(g.T_camera_grasp.linear())},
                      {"contact_camera", vec3(g.contact_camera)},
                      {"collision_free", g.collision_free}});
    if (i < r.choices.size()) {
      const GraspChoice& c = r.choices[i];
      grasps.back()["arm_choice"] = {
          {"orientations_tried", c.tried}, {"turn_deg", c.turn * 180 / M_PI}, {"flipped", c.flipped}};
    }
  }
  json timing = json::object();
  for (const auto& [stage, ms] : r.timings_ms) timing[stage] = ms;
  json out{{"status", r.ok ? "ok" : "error"}, {"error", r.message}, {"error_code", r.status},
           {"request_id", r.request_id}, {"grasps", grasps}, {"timing_ms", timing}};
  if (!r.notes.empty()) out["notes"] = r.notes;  // what graspd noted about the frame, where it did
  if (r.arm) {
    const auto trajectory = [](const TrajectoryInfo& t) {
      json points = json::array();
      for (const auto& p : t.points) {
        points.push_back({{"time", p.time}, {"positions", p.positions}, {"velocities", p.velocities}});
      }
      return json{{"joint_names", t.joint_names}, {"points", points}};
    };
    json plans = json::array();
    for (const auto& p : r.arm->plans) {
      json plan{{"grasp", p.grasp}, {"status", p.status}, {"reachable", p.reachable()}, {"planning_ms", p.planning_ms}};
      if (p.reachable()) {
        plan["to_pregrasp"] = trajectory(p.to_pregrasp);
        plan["approach"] = trajectory(p.approach);
        plan["lift"] = trajectory(p.lift);
      } else {
        plan["reason"] = p.reason;
      }
      plans.push_back(std::move(plan));
    }
    out["arm"] = {{"robot", r.arm->robot}, {"joint_names", r.arm->joint_names}, {"start", r.arm->start},
                  {"plans", plans}};
  }
  return out;
}

json status_to_json(const StatusInfo& s) {
  json workers = json::array();
  for (const auto& w : s.workers) {
    workers.push_back({{"name", w.name}, {"state", w.state}, {"pid", w.pid}, {"restarts", w.restarts},
                       {"frames_served", w.frames_served}, {"errors", w.errors},
                       {"latency_p50_ms", w.latency_p50_ms}, {"latency_p99_ms", w.latency_p99_ms}});
    if (!w.origin.empty()) {
      workers.back().update({{"origin", w.origin}, {"host", w.host}, {"in_flight", w.in_flight}, {"lost", w.lost},
                             {"heartbeat_age_s", w.heartbeat_age_s}});
    }
  }
  json out{{"version", s.version}, {"uptime_s", s.uptime_s}, {"ready", s.ready}, {"workers", workers},
            {"requests_received", s.requests_received}, {"results_ok", s.results_ok},
            {"results_error", s.results_error}, {"in_flight", s.in_flight},
            {"latency_p50_ms", s.latency_p50_ms}, {"latency_p99_ms", s.latency_p99_ms},
            {"proposer", s.proposer}, {"model", s.model}};
  if (!s.daemon_host.empty()) {
    out["daemon_host"] = s.daemon_host;
    out["daemon_pid"] = s.daemon_pid;
  }
  if (s.delivery) {
    out["delivery"] = {{"write_errors", s.delivery->write_errors},
                       {"results_undelivered", s.delivery->results_undelivered},
                       {"last_error", s.delivery->last_error}};
  }
  if (s.ros2) {
    const auto& r = *s.ros2;
    out["ros2"] = {{"image_topic", r.image_topic}, {"camera_info_topic", r.camera_info_topic},
                   {"poses_topic", r.poses_topic}, {"grasps_topic", r.grasps_topic},
                   {"base_frame", r.base_frame}, {"transform_source", r.transform_source},
                   {"image_writers", r.image_writers}, {"images_received", r.images_received},
                   {"camera_infos_received", r.camera_infos_received},
                   {"transforms_received", r.transforms_received}, {"images_served", r.images_served},
                   {"results_published", r.results_published}, {"skipped_busy", r.skipped_busy},
                   {"no_camera_info", r.no_camera_info}, {"no_transform", r.no_transform},
                   {"unsupported_encoding", r.unsupported_encoding}, {"size_mismatch", r.size_mismatch},
                   {"invalid_camera_info", r.invalid_camera_info}, {"last_error", r.last_error}};
  }
  return out;
}

cv::Mat1f depth_in_metres(const cv::Mat& depth, double depth_unit) {
  cv::Mat1f m;
  if (depth.type() == CV_16UC1) {
    depth.convertTo(m, CV_32F, depth_unit);
    m.setTo(std::numeric_limits<float>::quiet_NaN(), depth == 0);
  } else {
    m = depth.clone();
  }
  return m;
}

tl::expected<std::unique_ptr<octomap::OcTree>, std::string> read_octree(const std::vector<uint8_t>& bt) {
  // The header read here rather than by OcTree::readBinary, which reports every read on stderr.
  std::istringstream in(std::string(bt.begin(), bt.end()), std::ios::binary);
  const auto refuse = [](const std::string& why) { return tl::unexpected("not an OctoMap binary (.bt) map: " + why); };
  std::string line;
  if (!std::getline(in, line) || line.rfind("# Octomap OcTree binary file", 0) != 0) return refuse("no header");
  double resolution = 0;
  while (std::getline(in, line) && line != "data") {
    std::istringstream field(line);
    std::string key;
    field >> key;
    if (key == "id") {
      std::string id;
      field >> id;
      if (id != "OcTree") return refuse("a tree of type '" + id + "'");
    } else if (key == "res") {
      field >> resolution;
    }
  }
  if (line != "data" || !(resolution > 0)) return refuse("no resolution or no data");
  auto tree = std::make_unique<octomap::OcTree>(resolution);
  if (!tree->readBinaryData(in)) return refuse("its data end early");
  return tree;
}

}  // namespace graspd::formats
