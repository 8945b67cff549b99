// graspctl: the command-line client of graspd (request, status, watch).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <octomap/OcTree.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "graspd/client/client.hpp"
#include "graspd/client/files.hpp"
#include "graspd/common/runtime.hpp"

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
    graspd::client::Result r;
    r.request_id = request_id;
    r.status = error_code;
    r.message = message;
    std::cout << graspd::client::result_to_json(r).dump() << "\n";
  }
  return fail(message);
}

// graspctl status exit codes (as pg_isready's): scripts wait for readiness with them.
constexpr int kStatusReady = 0;
constexpr int kStatusNotReady = 1;
constexpr int kStatusNoAnswer = 2;

/// " on HOST (remote)", " (remote: lost on HOST)", " (remote: not joined)"; "" for a local worker.
std::string worker_place(const graspd::client::WorkerInfo& w) {
  if (w.origin != "remote") return "";
  if (w.lost) return " (remote: lost on " + w.host + ")";
  if (w.host.empty()) return " (remote: not joined)";
  return " on " + w.host + " (remote)";
}

void print_result(const graspd::client::Result& r) {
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
std::string map_line(const graspd::client::StreamMap& m) {
  return fmt::format("'{}': {} frames, {} voxels of {} m, newest {:.1f} s ago", m.stream_id, m.frames, m.voxels,
                     m.resolution, m.age_s);
}

nlohmann::json maps_json(const std::vector<graspd::client::StreamMap>& maps) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : maps) {
    out.push_back({{"stream_id", m.stream_id}, {"frames", m.frames}, {"voxels", m.voxels}, {"age_s", m.age_s},
                   {"resolution", m.resolution}});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graspctl: talk to a running graspd over DDS."};
  app.set_version_flag("--version", std::string("graspd ") + graspd::version());
  app.require_subcommand(1);
  uint32_t domain = 0;
  std::string service;
  double timeout = 10.0;
  bool as_json = false;

  auto* request = app.add_subcommand("request", "send one depth frame, wait for its grasps, print them");
  std::string depth_file, camera_file, mask_file, overlay_file, box_text, stream_id;
  request->add_option("--depth", depth_file, "16-bit PNG (mm) or 32-bit float TIFF (m)")->required()->check(CLI::ExistingFile);
  request->add_option("--camera", camera_file, "camera JSON (width, height, K, D, depth_unit, T_base_camera)")
      ->required()->check(CLI::ExistingFile);
  request->add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  graspd::add_service_option(*request, service);
  request->add_option("--timeout", timeout, "seconds to wait for the service and the result");
  auto* box_opt = request->add_option("--target-box", box_text, "only grasps whose contact lies in x,y,w,h (pixels)");
  auto* mask_opt = request->add_option("--target-mask", mask_file, "only grasps whose contact lies on non-zero pixels")
                       ->check(CLI::ExistingFile);
  box_opt->excludes(mask_opt);
  request->add_option("--stream-id", stream_id, "frames of one stream may be averaged by the service");
  request->add_flag("--json", as_json, "print one JSON object");
  std::string joint_state_text;
  request->add_option("--joint-state", joint_state_text,
                      "NAME=POSITION,...: publish the robot's joint state first (the arm is planned from it)");
  request->add_option("--overlay", overlay_file, "write the grasps drawn on the colourised depth (PNG)");

  auto* status = app.add_subcommand(
      "status", "print the service status; exit 0 when graspd is ready, 1 when it answers but is not ready, 2 when "
                "no daemon answers");
  double wait_s = 0;
  status->add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  graspd::add_service_option(*status, service);
  status->add_option("--timeout", timeout, "seconds to wait for a daemon's answer")->default_val(5.0);
  status->add_option("--wait", wait_s, "wait up to this many seconds for graspd to be ready (then as without)")
      ->check(CLI::NonNegativeNumber);
  status->add_flag("--json", as_json, "print one JSON object");

  auto* watch = app.add_subcommand("watch", "print every result graspd publishes until Ctrl-C");
  int count = 0;
  watch->add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  graspd::add_service_option(*watch, service);
  watch->add_option("--count", count, "stop after this many results (0 = never)");
  watch->add_flag("--json", as_json, "one JSON object per line");

  auto* map = app.add_subcommand("map", "the maps graspd keeps over each stream's frames (perception.map: kept)");
  std::string map_action, map_file, map_stream;
  map->add_option("action", map_action, "status: what each stream's map holds; clear: forget one (all without "
                                        "--stream); save FILE.bt: write one in OctoMap's format (octovis opens it)")
      ->required()
      ->check(CLI::IsMember({"status", "clear", "save"}));
  map->add_option("file", map_file, "save: the .bt file to write");
  map->add_option("--stream", map_stream, "the stream (DepthFrame.stream_id); save needs one");
  map->add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  graspd::add_service_option(*map, service);
  map->add_option("--timeout", timeout, "seconds to wait for graspd and its answer");
  map->add_flag("--json", as_json, "print one JSON object");

  CLI11_PARSE(app, argc, argv);
  graspd::install_shutdown_handlers();

  try {
    if (*request) {
      const auto bad_input = [&](const std::string& message) { return fail_request(as_json, "invalid_frame", message); };
      auto depth = graspd::client::read_depth_image(depth_file);
      if (!depth) return bad_input(depth.error());
      auto camera = graspd::client::read_camera_file(camera_file);
      if (!camera) return bad_input(camera.error());
      graspd::client::DepthRequest req;
      req.depth = *depth;
      req.camera = *camera;
      req.stream_id = stream_id;
      if (!box_text.empty()) {
        int x, y, w, h;
        if (std::sscanf(box_text.c_str(), "%d,%d,%d,%d", &x, &y, &w, &h) != 4 || x < 0 || y < 0 || w <= 0 || h <= 0) {
          return bad_input("--target-box must be x,y,w,h with x, y >= 0 and w, h > 0 (got '" + box_text + "')");
        }
        req.target_box = cv::Rect(x, y, w, h);
      }
      if (!mask_file.empty()) {
        req.target_mask = cv::imread(mask_file, cv::IMREAD_GRAYSCALE);
        if (req.target_mask.empty()) return bad_input("cannot read target mask '" + mask_file + "'");
      }
      Client client(domain, "", service);
      if (!joint_state_text.empty()) {
        std::vector<std::string> names;
        std::vector<double> positions;
        std::stringstream items(joint_state_text);
        for (std::string item; std::getline(items, item, ',');) {
          const auto eq = item.find('=');
          char* end = nullptr;
          const double v = eq == std::string::npos ? 0 : std::strtod(item.c_str() + eq + 1, &end);
          if (eq == std::string::npos || eq == 0 || end == item.c_str() + eq + 1 || *end != '\0') {
            return bad_input("--joint-state takes NAME=POSITION,... (got '" + item + "')");
          }
          names.push_back(item.substr(0, eq));
          positions.push_back(v);
        }
        client.send_joint_state(names, positions);
      }
      auto result = client.request_or_why(req, std::chrono::duration<double>(timeout));
      if (!result) return fail_request(as_json, result.error().status, result.error().message, result.error().request_id);
      if (as_json) {
        std::cout << graspd::client::result_to_json(*result).dump() << "\n";
      } else {
        print_result(*result);
      }
      if (!overlay_file.empty()) {
        if (const auto made = graspd::client::make_parent_dir(overlay_file); !made) return fail(made.error());
        // Planned in a kept map: the overlay shows what it knew around each grasp.
        std::unique_ptr<octomap::OcTree> kept;
        if (!stream_id.empty() && result->ok) {
          auto saved = client.saved_map(stream_id, std::chrono::duration<double>(timeout));
          if (saved) {
            kept = std::move(*saved);
          } else if (!as_json) {
            std::cout << "the overlay shows no map: " << saved.error() << "\n";
          }
        }
        const cv::Mat3b overlay = kept ? graspd::client::draw_overlay(*depth, *camera, *result, *kept)
                                       : graspd::client::draw_overlay(*depth, *camera, *result);
        if (!cv::imwrite(overlay_file, overlay)) return fail("cannot write overlay '" + overlay_file + "'");
        if (!as_json) std::cout << "overlay written to " << overlay_file << "\n";
      }
      if (!result->ok) {
        std::cerr << "graspctl: request " << result->request_id << " failed (" << result->status
                  << "): " << result->message << "\n";
        return 1;
      }
      return 0;
    }
    if (*status) {
      Client client(domain, "", service);
      // --wait: until ready (or the time is up); then the newest status, whatever it says.
      const bool became_ready = wait_s > 0 && client.wait_ready(std::chrono::duration<double>(wait_s)).has_value();
      auto s = client.status(std::chrono::duration<double>(wait_s > 0 && !became_ready ? 0.0 : timeout));
      if (!s) return fail(s.error(), kStatusNoAnswer);
      // The maps graspd keeps (perception.map kept), when a planner answers for them.
      const auto maps = s->ready ? client.map(graspd::client::MapAction::Status, "", std::chrono::duration<double>(timeout))
                                 : tl::expected<graspd::client::MapAnswer, std::string>(tl::unexpected(std::string("not ready")));
      if (as_json) {
        auto json = graspd::client::status_to_json(*s);
        json["domain"] = domain;
        json["service"] = service;
        if (maps) json["map"] = {{"mode", maps->mode}, {"maps", maps_json(maps->maps)}};
        std::cout << json.dump() << "\n";
      } else {
        std::cout << fmt::format("graspd {} on domain {}{}: {}, up {:.0f} s, proposer '{}'\n", s->version, domain,
                                 service.empty() ? "" : ", service " + service, s->ready ? "ready" : "NOT READY",
                                 s->uptime_s, s->proposer);
        std::cout << fmt::format("requests {} (ok {}, error {}, in flight {}), latency p50 {:.1f} ms p99 {:.1f} ms\n",
                                 s->requests_received, s->results_ok, s->results_error, s->in_flight,
                                 s->latency_p50_ms, s->latency_p99_ms);
        if (!s->daemon_host.empty()) std::cout << fmt::format("daemon on {} (pid {})\n", s->daemon_host, s->daemon_pid);
        for (const auto& w : s->workers) {
          std::cout << fmt::format(
              "  {:<11} {:<10} pid {:<7} restarts {:<3} served {:<6} errors {:<4} p50 {:.1f} ms p99 {:.1f} ms{}\n",
              w.name, w.state, w.pid, w.restarts, w.frames_served, w.errors, w.latency_p50_ms, w.latency_p99_ms,
              worker_place(w));
        }
        if (s->ros2) {
          const auto& r = *s->ros2;
          std::cout << fmt::format("ROS 2: {} + {} ({} camera writers), pose from {}, grasps on {} and {} in '{}'\n",
                                   r.image_topic, r.camera_info_topic, r.image_writers, r.transform_source,
                                   r.poses_topic, r.grasps_topic, r.base_frame);
          std::cout << fmt::format("  images {} served {} skipped (busy) {}; not served: no camera_info {}, no "
                                   "transform {}, encoding {}, size {}, camera_info {}\n",
                                   r.images_received, r.images_served, r.skipped_busy, r.no_camera_info,
                                   r.no_transform, r.unsupported_encoding, r.size_mismatch, r.invalid_camera_info);
          if (!r.last_error.empty()) std::cout << "  last: " << r.last_error << "\n";
        }
        if (maps && maps->mode == "kept") {
          std::cout << fmt::format("kept maps: {}\n", maps->maps.empty() ? std::string("none yet") : "");
          for (const auto& m : maps->maps) std::cout << "  stream " << map_line(m) << "\n";
        }
        if (s->delivery && s->delivery->write_errors > 0) {
          std::cout << fmt::format("failed writes {} (answers lost {}), last: {}\n", s->delivery->write_errors,
                                   s->delivery->results_undelivered, s->delivery->last_error);
        }
      }
      return s->ready ? kStatusReady : kStatusNotReady;
    }
    if (*map) {
      if (map_action == "save" && (map_file.empty() || map_stream.empty())) {
        return fail("map save needs the file to write and --stream (graspctl map save FILE.bt --stream ID)");
      }
      if (map_action != "save" && !map_file.empty()) return fail("map " + map_action + " takes no file");
      using graspd::client::MapAction;
      const MapAction action = map_action == "status" ? MapAction::Status
                               : map_action == "clear" ? MapAction::Clear
                                                       : MapAction::Save;
      Client client(domain, "", service);
      auto answer = client.map(action, map_stream, std::chrono::duration<double>(timeout));
      if (!answer) return fail("map " + map_action + ": " + answer.error());
      if (action == MapAction::Save) {
        if (const auto made = graspd::client::make_parent_dir(map_file); !made) return fail(made.error());
        std::ofstream out(map_file, std::ios::binary);
        out.write(reinterpret_cast<const char*>(answer->octree.data()), static_cast<std::streamsize>(answer->octree.size()));
        if (!out.flush()) return fail("cannot write '" + map_file + "'");
      }
      if (as_json) {
        nlohmann::json j{{"action", map_action}, {"mode", answer->mode}, {"maps", maps_json(answer->maps)}};
        if (action == MapAction::Save) j["file"] = map_file;
        std::cout << j.dump() << "\n";
        return 0;
      }
      if (answer->mode != "kept") std::cout << "graspd keeps no map: perception.map is '" << answer->mode << "'\n";
      for (const auto& m : answer->maps) {
        std::cout << (action == MapAction::Clear ? "cleared " : "stream ") << map_line(m) << "\n";
      }
      if (action == MapAction::Status && answer->mode == "kept" && answer->maps.empty()) std::cout << "no map yet\n";
      if (action == MapAction::Save) std::cout << "written to " << map_file << " (" << answer->octree.size() << " bytes)\n";
      return 0;
    }
    if (*watch) {
      Client client(domain, "", service);
      int seen = 0;
      client.watch(
          [&](const graspd::client::Result& r) {
            if (as_json) {
              std::cout << graspd::client::result_to_json(r).dump() << std::endl;
            } else {
              print_result(r);
              std::cout.flush();
            }
            return count == 0 || ++seen < count;
          },
          [] { return graspd::shutdown_requested(); });
      return 0;
    }
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return 0;
}
