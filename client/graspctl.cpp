// graspctl: the command-line client of graspd (request, status, watch, map).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <octomap/OcTree.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "graspd/client/client.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/formats/files.hpp"
#include "graspd/formats/overlay.hpp"

namespace {

using graspd::client::Client;

int fail(const std::string& message, int code = 1) {
  std::cerr << "graspctl: " << message << "\n";
  return code;
}

/// `graspctl request` ended without graspd's answer (bad input here, graspd not ready, no result in
/// time): with --json it still prints its one object, with the status graspd would have given
/// ("invalid_frame", "unavailable", "timeout"); the message goes to stderr either way.
int fail_request(bool as_json, const std::string& error_code, const std::string& message, uint64_t request_id = 0) {
  if (as_json) {
    graspd::formats::Result r;
    r.request_id = request_id;
    r.status = error_code;
    r.message = message;
    std::cout << graspd::formats::result_to_json(r).dump() << "\n";
  }
  return fail(message);
}

// graspctl status exit codes (as pg_isready's): scripts wait for readiness with them.
constexpr int kStatusReady = 0;
constexpr int kStatusNotReady = 1;
constexpr int kStatusNoAnswer = 2;

/// " on HOST (remote)", " (remote: lost on HOST)", " (remote: not joined)"; "" for a local worker.
std::string worker_place(const graspd::formats::WorkerInfo& w) {
  if (w.origin != "remote") return "";
  if (w.lost) return " (remote: lost on " + w.host + ")";
  if (w.host.empty()) return " (remote: not joined)";
  return " on " + w.host + " (remote)";
}

void print_result(const graspd::formats::Result& r) {
  std::cout << fmt::format("request {}: {}{}\n", r.request_id, r.ok ? "ok" : r.status,
                           r.message.empty() ? "" : " - " + r.message);
  if (r.ok) {
    std::cout << fmt::format("{} grasps (base frame; quaternion w x y z)\n", r.grasps.size());
    std::cout << fmt::format("{:>3} {:>6} {:>7}  {:>26}  {:>33}  {:>9}\n", "#", "conf", "width", "position [m]",
                             "orientation", "pixel");
    int i = 1;
    for (const auto& g : r.grasps) {
      const auto p = g.T_base_grasp.translation();
      const Eigen::Quaterniond q(g.T_base_grasp.linear());
      std::cout << fmt::format("{:>3} {:>6.3f} {:>6.1f}mm  [{:>7.3f} {:>7.3f} {:>7.3f}]  [{:>6.3f} {:>6.3f} {:>6.3f} {:>6.3f}]  ({:>3},{:>3})\n",
                               i++, g.confidence, g.width * 1000, p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z(), g.u, g.v);
    }
    if (r.arm) {
      std::cout << fmt::format("arm ({}): {} grasps planned\n", r.arm->robot, r.arm->plans.size());
      for (const auto& p : r.arm->plans) {
        // How the orientation was chosen: "turned +30 deg, flipped, 5 orientations tried".
        std::string chosen;
        if (p.grasp < r.choices.size()) {
          const auto& c = r.choices[p.grasp];
          chosen = fmt::format(" [{}{}, {} orientation{} tried]",
                               c.turn != 0 ? fmt::format("turned {:+.0f} deg", c.turn * 180 / M_PI) : "as proposed",
                               c.flipped ? ", flipped" : "", c.tried, c.tried == 1 ? "" : "s");
        }
        if (p.reachable()) {
          std::cout << fmt::format("{:>3} reachable: {:.2f} s to the pre-grasp pose, {:.2f} s approach, {:.2f} s lift "
                                   "({:.1f} ms to plan){}\n",
                                   p.grasp + 1, p.to_pregrasp.points.empty() ? 0.0 : p.to_pregrasp.points.back().time,
                                   p.approach.points.empty() ? 0.0 : p.approach.points.back().time,
                                   p.lift.points.empty() ? 0.0 : p.lift.points.back().time, p.planning_ms, chosen);
        } else {
          std::cout << fmt::format("{:>3} {}: {}{}\n", p.grasp + 1, p.status, p.reason, chosen);
        }
      }
    }
  }
  for (const auto& note : r.notes) std::cout << "note: " << note << "\n";
  std::string t;
  for (const auto& [stage, ms] : r.timings_ms) t += fmt::format(" {} {:.1f} ms,", stage, ms);
  if (!t.empty()) std::cout << "timing:" << t.substr(0, t.size() - 1) << "\n";
}

/// One stream's kept map, as `graspctl map` and `graspctl status` print it.
std::string map_line(const graspd::formats::StreamMap& m) {
  return fmt::format("'{}': {} frames, {} voxels of {} m, newest {:.1f} s ago", m.stream_id, m.frames, m.voxels,
                     m.resolution, m.age_s);
}

nlohmann::json maps_json(const std::vector<graspd::formats::StreamMap>& maps) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : maps) {
    out.push_back({{"stream_id", m.stream_id}, {"frames", m.frames}, {"voxels", m.voxels}, {"age_s", m.age_s},
                   {"resolution", m.resolution}});
  }
  return out;
}

/// What every subcommand takes (the options bind to one instance, shared).
struct Common {
  uint32_t domain = 0;
  std::string service;
  double timeout = 10.0;
  bool as_json = false;
};

struct RequestOptions {
  std::string depth_file, camera_file, mask_file, overlay_file, box_text, stream_id, joint_state_text;
};

/// --joint-state NAME=POSITION,...: the names and positions, or why not.
tl::expected<std::pair<std::vector<std::string>, std::vector<double>>, std::string> parse_joint_state(
    const std::string& text) {
  std::vector<std::string> names;
  std::vector<double> positions;
  std::stringstream items(text);
  for (std::string item; std::getline(items, item, ',');) {
    const auto eq = item.find('=');
    char* end = nullptr;
    const double v = eq == std::string::npos ? 0 : std::strtod(item.c_str() + eq + 1, &end);
    if (eq == std::string::npos || eq == 0 || end == item.c_str() + eq + 1 || *end != '\0') {
      return tl::unexpected("--joint-state takes NAME=POSITION,... (got '" + item + "')");
    }
    names.push_back(item.substr(0, eq));
    positions.push_back(v);
  }
  return std::make_pair(std::move(names), std::move(positions));
}

/// The request's files and target as a DepthRequest, or why not.
tl::expected<graspd::formats::DepthRequest, std::string> read_request(const RequestOptions& o) {
  auto depth = graspd::formats::read_depth_image(o.depth_file);
  if (!depth) return tl::unexpected(depth.error());
  auto camera = graspd::formats::read_camera_file(o.camera_file);
  if (!camera) return tl::unexpected(camera.error());
  graspd::formats::DepthRequest req;
  req.depth = *depth;
  req.camera = *camera;
  req.stream_id = o.stream_id;
  if (!o.box_text.empty()) {
    int x, y, w, h;
    if (std::sscanf(o.box_text.c_str(), "%d,%d,%d,%d", &x, &y, &w, &h) != 4 || x < 0 || y < 0 || w <= 0 || h <= 0) {
      return tl::unexpected("--target-box must be x,y,w,h with x, y >= 0 and w, h > 0 (got '" + o.box_text + "')");
    }
    req.target_box = cv::Rect(x, y, w, h);
  }
  if (!o.mask_file.empty()) {
    req.target_mask = cv::imread(o.mask_file, cv::IMREAD_GRAYSCALE);
    if (req.target_mask.empty()) return tl::unexpected("cannot read target mask '" + o.mask_file + "'");
  }
  return req;
}

/// The overlay of a result; planned in a kept map, it shows what the map knew around each grasp.
int write_overlay(const Common& c, const RequestOptions& o, Client& client, const graspd::formats::DepthRequest& req,
                  const graspd::formats::Result& result) {
  if (const auto made = graspd::formats::make_parent_dir(o.overlay_file); !made) return fail(made.error());
  std::unique_ptr<octomap::OcTree> kept;
  if (!o.stream_id.empty() && result.ok) {
    auto saved = client.saved_map(o.stream_id, std::chrono::duration<double>(c.timeout));
    if (saved) {
      kept = std::move(*saved);
    } else if (!c.as_json) {
      std::cout << "the overlay shows no map: " << saved.error() << "\n";
    }
  }
  const cv::Mat3b overlay = kept ? graspd::formats::draw_overlay(req.depth, req.camera, result, *kept)
                                 : graspd::formats::draw_overlay(req.depth, req.camera, result);
  if (!cv::imwrite(o.overlay_file, overlay)) return fail("cannot write overlay '" + o.overlay_file + "'");
  if (!c.as_json) std::cout << "overlay written to " << o.overlay_file << "\n";
  return 0;
}

int run_request(const Common& c, const RequestOptions& o) {
  const auto bad_input = [&](const std::string& message) { return fail_request(c.as_json, "invalid_frame", message); };
  auto req = read_request(o);
  if (!req) return bad_input(req.error());
  Client client(c.domain, "", c.service);
  if (!o.joint_state_text.empty()) {
    const auto joints = parse_joint_state(o.joint_state_text);
    if (!joints) return bad_input(joints.error());
    client.send_joint_state(joints->first, joints->second);
  }
  auto result = client.request_or_why(*req, std::chrono::duration<double>(c.timeout));
  if (!result) return fail_request(c.as_json, result.error().status, result.error().message, result.error().request_id);
  if (c.as_json) {
    std::cout << graspd::formats::result_to_json(*result).dump() << "\n";
  } else {
    print_result(*result);
  }
  if (!o.overlay_file.empty()) {
    if (const int failed = write_overlay(c, o, client, *req, *result); failed != 0) return failed;
  }
  if (!result->ok) {
    std::cerr << "graspctl: request " << result->request_id << " failed (" << result->status << "): " << result->message
              << "\n";
    return 1;
  }
  return 0;
}

void print_status(const Common& c, const graspd::formats::StatusInfo& s,
                  const tl::expected<graspd::formats::MapAnswer, std::string>& maps) {
  std::cout << fmt::format("graspd {} on domain {}{}: {}, up {:.0f} s, proposer '{}'\n", s.version, c.domain,
                           c.service.empty() ? "" : ", service " + c.service, s.ready ? "ready" : "NOT READY",
                           s.uptime_s, s.proposer);
  std::cout << fmt::format("requests {} (ok {}, error {}, in flight {}), latency p50 {:.1f} ms p99 {:.1f} ms\n",
                           s.requests_received, s.results_ok, s.results_error, s.in_flight, s.latency_p50_ms,
                           s.latency_p99_ms);
  if (!s.daemon_host.empty()) std::cout << fmt::format("daemon on {} (pid {})\n", s.daemon_host, s.daemon_pid);
  for (const auto& w : s.workers) {
    std::cout << fmt::format(
        "  {:<11} {:<10} pid {:<7} restarts {:<3} served {:<6} errors {:<4} p50 {:.1f} ms p99 {:.1f} ms{}\n", w.name,
        w.state, w.pid, w.restarts, w.frames_served, w.errors, w.latency_p50_ms, w.latency_p99_ms, worker_place(w));
  }
  if (s.ros2) {
    const auto& r = *s.ros2;
    std::cout << fmt::format("ROS 2: {} + {} ({} camera writers), pose from {}, grasps on {} and {} in '{}'\n",
                             r.image_topic, r.camera_info_topic, r.image_writers, r.transform_source, r.poses_topic,
                             r.grasps_topic, r.base_frame);
    std::cout << fmt::format("  images {} served {} skipped (busy) {}; not served: no camera_info {}, no "
                             "transform {}, encoding {}, size {}, camera_info {}\n",
                             r.images_received, r.images_served, r.skipped_busy, r.no_camera_info, r.no_transform,
                             r.unsupported_encoding, r.size_mismatch, r.invalid_camera_info);
    if (!r.last_error.empty()) std::cout << "  last: " << r.last_error << "\n";
  }
  if (maps && maps->mode == "kept") {
    std::cout << fmt::format("kept maps: {}\n", maps->maps.empty() ? std::string("none yet") : "");
    for (const auto& m : maps->maps) std::cout << "  stream " << map_line(m) << "\n";
  }
  if (s.delivery && s.delivery->write_errors > 0) {
    std::cout << fmt::format("failed writes {} (answers lost {}), last: {}\n", s.delivery->write_errors,
                             s.delivery->results_undelivered, s.delivery->last_error);
  }
}

int run_status(const Common& c, double wait_s) {
  Client client(c.domain, "", c.service);
  // --wait: until ready (or the time is up); then the newest status, whatever it says.
  const bool became_ready = wait_s > 0 && client.wait_ready(std::chrono::duration<double>(wait_s)).has_value();
  auto s = client.status(std::chrono::duration<double>(wait_s > 0 && !became_ready ? 0.0 : c.timeout));
  if (!s) return fail(s.error(), kStatusNoAnswer);
  // The maps graspd keeps (perception.map kept), when a planner answers for them.
  using MapAnswer = tl::expected<graspd::formats::MapAnswer, std::string>;
  const auto wait = std::chrono::duration<double>(c.timeout);
  const MapAnswer maps = s->ready ? client.map(graspd::formats::MapAction::Status, "", wait)
                                  : MapAnswer(tl::unexpected(std::string("not ready")));
  if (c.as_json) {
    auto json = graspd::formats::status_to_json(*s);
    json["domain"] = c.domain;
    json["service"] = c.service;
    if (maps) json["map"] = {{"mode", maps->mode}, {"maps", maps_json(maps->maps)}};
    std::cout << json.dump() << "\n";
  } else {
    print_status(c, *s, maps);
  }
  return s->ready ? kStatusReady : kStatusNotReady;
}

struct MapOptions {
  std::string action, file, stream;
};

int run_map(const Common& c, const MapOptions& o) {
  if (o.action == "save" && (o.file.empty() || o.stream.empty())) {
    return fail("map save needs the file to write and --stream-id (graspctl map save FILE.bt --stream-id ID)");
  }
  if (o.action != "save" && !o.file.empty()) return fail("map " + o.action + " takes no file");
  using graspd::formats::MapAction;
  const MapAction action = o.action == "status" ? MapAction::Status
                           : o.action == "clear" ? MapAction::Clear
                                                 : MapAction::Save;
  Client client(c.domain, "", c.service);
  auto answer = client.map(action, o.stream, std::chrono::duration<double>(c.timeout));
  if (!answer) return fail("map " + o.action + ": " + answer.error());
  if (action == MapAction::Save) {
    if (const auto made = graspd::formats::make_parent_dir(o.file); !made) return fail(made.error());
    std::ofstream out(o.file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(answer->octree.data()),
              static_cast<std::streamsize>(answer->octree.size()));
    if (!out.flush()) return fail("cannot write '" + o.file + "'");
  }
  if (c.as_json) {
    nlohmann::json j{{"action", o.action}, {"mode", answer->mode}, {"maps", maps_json(answer->maps)}};
    if (action == MapAction::Save) j["file"] = o.file;
    std::cout << j.dump() << "\n";
    return 0;
  }
  if (answer->mode != "kept") std::cout << "graspd keeps no map: perception.map is '" << answer->mode << "'\n";
  for (const auto& m : answer->maps) {
    std::cout << (action == MapAction::Clear ? "cleared " : "stream ") << map_line(m) << "\n";
  }
  if (action == MapAction::Status && answer->mode == "kept" && answer->maps.empty()) std::cout << "no map yet\n";
  if (action == MapAction::Save) std::cout << "written to " << o.file << " (" << answer->octree.size() << " bytes)\n";
  return 0;
}

int run_watch(const Common& c, int count) {
  Client client(c.domain, "", c.service);
  int seen = 0;
  client.watch(
      [&](const graspd::formats::Result& r) {
        if (c.as_json) {
          std::cout << graspd::formats::result_to_json(r).dump() << std::endl;
        } else {
          print_result(r);
          std::cout.flush();
        }
        return count == 0 || ++seen < count;
      },
      [] { return graspd::shutdown_requested(); });
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graspctl: talk to a running graspd over DDS."};
  app.set_version_flag("--version", std::string("graspd ") + graspd::version());
  app.require_subcommand(1);
  Common c;

  auto* request = app.add_subcommand("request", "send one depth frame, wait for its grasps, print them");
  RequestOptions r;
  request->add_option("--depth", r.depth_file, "16-bit PNG (mm) or 32-bit float TIFF (m)")
      ->required()
      ->check(CLI::ExistingFile);
  request->add_option("--camera", r.camera_file, "camera JSON (width, height, K, D, depth_unit, T_base_camera)")
      ->required()->check(CLI::ExistingFile);
  request->add_option("--domain", c.domain, "DDS domain id")->check(CLI::Range(0, 232));
  graspd::add_service_option(*request, c.service);
  request->add_option("--timeout", c.timeout, "seconds to wait for the service and the result");
  auto* box_opt = request->add_option("--target-box", r.box_text, "only grasps whose contact lies in x,y,w,h (pixels)");
  auto* mask_opt =
      request->add_option("--target-mask", r.mask_file, "only grasps whose contact lies on non-zero pixels")
          ->check(CLI::ExistingFile);
  box_opt->excludes(mask_opt);
  request->add_option("--stream-id", r.stream_id,
                      "the frame's stream: its frames may be averaged, and with perception.map kept graspd plans "
                      "it in that stream's map");
  request->add_flag("--json", c.as_json, "print one JSON object");
  request->add_option("--joint-state", r.joint_state_text,
                      "NAME=POSITION,...: publish the robot's joint state first (the arm is planned from it)");
  request->add_option("--overlay", r.overlay_file,
                      "write the grasps drawn on the colourised depth (PNG); with --stream-id and a kept map, also "
                      "what the map knew around each grasp (occupied, unknown)");

  auto* status = app.add_subcommand(
      "status", "print the service status; exit 0 when graspd is ready, 1 when it answers but is not ready, 2 when "
                "no daemon answers");
  double wait_s = 0;
  status->add_option("--domain", c.domain, "DDS domain id")->check(CLI::Range(0, 232));
  graspd::add_service_option(*status, c.service);
  status->add_option("--timeout", c.timeout, "seconds to wait for a daemon's answer")->default_val(5.0);
  status->add_option("--wait", wait_s, "wait up to this many seconds for graspd to be ready (then as without)")
      ->check(CLI::NonNegativeNumber);
  status->add_flag("--json", c.as_json, "print one JSON object");

  auto* watch = app.add_subcommand("watch", "print every result graspd publishes until Ctrl-C");
  int count = 0;
  watch->add_option("--domain", c.domain, "DDS domain id")->check(CLI::Range(0, 232));
  graspd::add_service_option(*watch, c.service);
  watch->add_option("--count", count, "stop after this many results (0 = never)");
  watch->add_flag("--json", c.as_json, "one JSON object per line");

  auto* map = app.add_subcommand("map", "the maps graspd keeps over each stream's frames (perception.map: kept)");
  MapOptions m;
  map->add_option("action", m.action, "status: what each stream's map holds; clear: forget one (all without "
                                      "--stream-id); save FILE.bt: write one in OctoMap's format (octovis opens it)")
      ->required()
      ->check(CLI::IsMember({"status", "clear", "save"}));
  map->add_option("file", m.file, "save: the .bt file to write");
  map->add_option("--stream-id,--stream", m.stream,
                  "the stream (DepthFrame.stream_id, as graspctl request --stream-id); save needs one");
  map->add_option("--domain", c.domain, "DDS domain id")->check(CLI::Range(0, 232));
  graspd::add_service_option(*map, c.service);
  map->add_option("--timeout", c.timeout, "seconds to wait for graspd and its answer");
  map->add_flag("--json", c.as_json, "print one JSON object");

  CLI11_PARSE(app, argc, argv);
  graspd::install_shutdown_handlers();

  try {
    if (*request) return run_request(c, r);
    if (*status) return run_status(c, wait_s);
    if (*map) return run_map(c, m);
    if (*watch) return run_watch(c, count);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return 0;
}
