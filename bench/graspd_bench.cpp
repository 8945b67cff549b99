// graspd-bench: benchmarks against a live graspd over DDS.
//   latency  sends K frames one after another and reports end-to-end and per-stage p50/p99.
//   run      the thesis's grasping protocols through graspd and graspd-mockrobot --serve (or in-process).
//   ik       inverse kinematics of a robot description on random reachable poses (TRAC-IK's benchmark).
//   arm      the arm's motion planning for the best grasps of benchmark scenes.
//   overload, chaos, soak   graspd under too much load, under faults, and for a long time (stress.cpp).
//   pool                    graspd with 1, 2, 3 inference workers: what the pool serves (stress.cpp).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <thread>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "graspd/bench/arm_benchmark.hpp"
#include "graspd/bench/ik_benchmark.hpp"
#include "graspd/bench/live.hpp"
#include "graspd/bench/load.hpp"
#include "graspd/bench/protocol.hpp"
#include "graspd/client/client.hpp"
#include "graspd/client/ros2_camera.hpp"
#include "graspd/common/latency.hpp"
#include "graspd/common/paths.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/formats/files.hpp"
#include "graspd/formats/overlay.hpp"
#include "graspd/kinematics/robot.hpp"
#include "graspd/service/child_process.hpp"
#include "graspd/sim/tabletop.hpp"
#include "stress.hpp"

#include <opencv2/imgcodecs.hpp>

namespace {

using graspd::bench::machine_description;

/// One timed frame: end-to-end milliseconds, grasps and the service's stage timings; nullopt when
/// the answer was an error.
struct Timed {
  double ms = 0;
  size_t grasps = 0;
  std::vector<std::pair<std::string, double>> stages;
};

/// Sends one frame at a time as a native client and waits for its result.
std::function<std::optional<Timed>()> native_sender(graspd::client::Client& client,
                                                    const graspd::formats::DepthRequest& req) {
  return [&client, &req]() -> std::optional<Timed> {
    const auto start = std::chrono::steady_clock::now();
    const uint64_t id = client.send(req);
    auto result = client.wait_result(id, std::chrono::seconds(30));
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!result) throw std::runtime_error(result.error());
    if (!result->ok) return std::nullopt;
    return Timed{ms, result->grasps.size(), result->timings_ms};
  };
}

/// Sends one frame at a time as a ROS 2 camera (Image + CameraInfo, pose on rt/tf_static) and
/// waits for the PoseArray: graspd's ROS 2 front end (docs/ros2.md) end to end.
std::function<std::optional<Timed>()> ros2_sender(graspd::client::Ros2Camera& camera,
                                                  const graspd::formats::DepthRequest& req) {
  return [&camera, &req, n = uint32_t{0}]() mutable -> std::optional<Timed> {
    graspd::client::Ros2Camera::Shot shot{req.depth, req.camera, {1, ++n}};
    const auto start = std::chrono::steady_clock::now();
    camera.publish(shot);
    const auto answer = camera.await(shot, std::chrono::seconds(30));
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!answer.status) throw std::runtime_error("no answer from graspd's ROS 2 front end within 30 s");
    if (!answer.ok()) return std::nullopt;
    return Timed{ms, answer.poses.size(), {}};
  };
}

int latency(uint32_t domain, const std::string& service, const std::string& depth_file, const std::string& camera_file,
            int frames, int warmup, bool as_json, bool over_ros2) {
  auto depth = graspd::formats::read_depth_image(depth_file);
  if (!depth) throw std::runtime_error(depth.error());
  auto camera = graspd::formats::read_camera_file(camera_file);
  if (!camera) throw std::runtime_error(camera.error());
  graspd::formats::DepthRequest req;
  req.depth = *depth;
  req.camera = *camera;

  graspd::client::Client client(domain, "", service);
  auto ready = client.wait_ready(std::chrono::seconds(30));
  if (!ready) throw std::runtime_error(ready.error());
  std::unique_ptr<graspd::client::Ros2Camera> ros2_camera;
  std::function<std::optional<Timed>()> send_one = native_sender(client, req);
  if (over_ros2) {
    const auto status = client.status(std::chrono::seconds(5));
    if (!status || !status->ros2) {
      throw std::runtime_error("graspd on this domain runs no ROS 2 front end (ros2.enabled: --config deploy/ros2.yaml)");
    }
    ros2_camera = std::make_unique<graspd::client::Ros2Camera>(domain);
    if (!ros2_camera->wait_connected(std::chrono::seconds(30))) {
      throw std::runtime_error("graspd's ROS 2 front end did not match the camera topics within 30 s");
    }
    ros2_camera->broadcast(req.camera.T_base_camera, /*is_static=*/true);
    send_one = ros2_sender(*ros2_camera, req);
  }

  std::vector<double> end_to_end;
  std::map<std::string, std::vector<double>> stages;
  size_t grasps = 0;
  int errors = 0;
  for (int i = 0; i < warmup + frames && !graspd::shutdown_requested(); ++i) {
    const auto timed = send_one();
    if (i < warmup) continue;
    if (!timed) {
      ++errors;
      continue;
    }
    end_to_end.push_back(timed->ms);
    grasps += timed->grasps;
    for (const auto& [stage, stage_ms] : timed->stages) stages[stage].push_back(stage_ms);
  }
  const auto stats = [](const std::vector<double>& v) {
    return nlohmann::json{{"p50_ms", graspd::quantile(v, 0.5)}, {"p99_ms", graspd::quantile(v, 0.99)},
                          {"n", v.size()}};
  };
  nlohmann::json report{{"frames", frames},
                        {"path", over_ros2 ? "ros2" : "native"},
                        {"errors", errors},
                        {"image", fmt::format("{}x{}", depth->cols, depth->rows)},
                        {"grasps_per_frame", end_to_end.empty() ? 0.0 : double(grasps) / end_to_end.size()},
                        {"end_to_end", stats(end_to_end)},
                        {"machine", machine_description()}};
  for (const auto& [stage, v] : stages) report["stages"][stage] = stats(v);
  if (as_json) {
    std::cout << report.dump(2) << "\n";
  } else {
    std::cout << fmt::format("graspd latency{}, {} frames of {} ({} errors), {}\n",
                             over_ros2 ? " through the ROS 2 front end" : "", frames,
                             report["image"].get<std::string>(), errors, report["machine"].get<std::string>());
    std::cout << fmt::format("  {:<16} {:>9} {:>9}\n", "stage", "p50 [ms]", "p99 [ms]");
    std::cout << fmt::format("  {:<16} {:>9.2f} {:>9.2f}\n", "end_to_end", report["end_to_end"]["p50_ms"].get<double>(),
                             report["end_to_end"]["p99_ms"].get<double>());
    for (const auto& [stage, v] : stages) {
      std::cout << fmt::format("  {:<16} {:>9.2f} {:>9.2f}\n", stage, graspd::quantile(v, 0.5), graspd::quantile(v, 0.99));
    }
  }
  return errors == 0 ? 0 : 1;
}

/// graspd and graspd-mockrobot --serve started beside this binary for one run (--spawn).
/// They run the user's configuration with the proposer of the run (a copy in a temporary file)
/// and log warnings only, so that the progress line stays readable.
struct SpawnedService {
  SpawnedService(const graspd::bench::LiveOptions& live, const std::string& config_file, const std::string& proposer,
                 bool arm, int views) {
    YAML::Node yaml = config_file.empty() ? YAML::Node(YAML::NodeType::Map) : YAML::LoadFile(config_file);
    yaml["inference"]["proposer"] = proposer;
    if (arm) yaml["planner"]["arm"]["enabled"] = true;
    if (arm && views > 0) yaml["perception"]["map"] = "kept";  // what the head sees is kept
    config_copy = (std::filesystem::temp_directory_path() / fmt::format("graspd-bench-{}.yaml", getpid())).string();
    std::ofstream(config_copy) << YAML::Dump(yaml) << "\n";
    const std::string dir = graspd::executable_dir();
    std::vector<std::string> args = graspd::place_args(live.domain_id, live.service);
    args.insert(args.end(), {"--config", config_copy, "--log-level", "warn"});
    std::cerr << "starting graspd and graspd-mockrobot --serve on " << graspd::place_text(live.domain_id, live.service)
              << " (proposer " << proposer << ")\n";
    daemon = std::make_unique<graspd::service::ChildProcess>(dir + "/graspd", args);
    args.push_back("--serve");
    robot = std::make_unique<graspd::service::ChildProcess>(dir + "/graspd-mockrobot", args);
  }
  ~SpawnedService() {
    robot->stop(std::chrono::milliseconds(5000));
    daemon->stop(std::chrono::milliseconds(5000));
    std::error_code ignored;
    std::filesystem::remove(config_copy, ignored);
  }
  std::string config_copy;
  std::unique_ptr<graspd::service::ChildProcess> daemon, robot;
};

/// One proposer's run of the protocol: its report, with the overlays of a few attempts written into
/// report_dir when that is set.
graspd::bench::ProtocolReport run_one(const graspd::bench::ProtocolConfig& p, const graspd::Config& config,
                                      bool in_process, const graspd::bench::LiveOptions& live, bool spawn,
                                      const std::string& config_file, const std::string& report_dir) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> overlays;
  const auto keep_overlay = [&](const graspd::bench::AttemptView& a) {
    if (report_dir.empty() || overlays.size() >= 4) return;
    const auto camera = graspd::formats::camera_info(graspd::sim::thesis_camera(), a.T_world_camera);
    graspd::formats::Result shown;
    shown.ok = true;
    shown.grasps = a.grasps;
    const std::string name = fmt::format("attempt{}_{}.png", overlays.size() + 1, a.attempt.outcome == "success" ? "success" : "failure");
    cv::imwrite(report_dir + "/" + name, graspd::formats::draw_overlay(a.depth, camera, shown));
    overlays.push_back(name);
  };
  const auto progress = [&](int done, int total, const graspd::bench::ProtocolReport& r) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << fmt::format("\r{}: scene {}/{}  attempts {}  GSR {:.1f}%  elapsed {:.0f} s  ETA {:.0f} s   ", p.proposer,
                             done, total, r.attempts, 100 * r.gsr(), elapsed, elapsed / done * (total - done))
              << std::flush;
  };
  std::unique_ptr<SpawnedService> spawned;
  if (!in_process && spawn) {
    spawned = std::make_unique<SpawnedService>(live, config_file, p.proposer, p.executor == "arm", p.views);
  }
  graspd::bench::LiveOptions options = live;
  options.dds_xml = config.dds_xml();
  auto report = in_process ? graspd::bench::run_in_process(p, config, progress, keep_overlay)
                           : graspd::bench::run_live(p, options, progress, keep_overlay);
  std::cerr << "\n";
  if (!report_dir.empty()) {
    graspd::bench::write_markdown_report(report, report_dir, overlays);
    std::cout << "report written to " << report_dir << "/report.md\n";
  }
  return report;
}

void print_summary(const graspd::bench::ProtocolReport& report) {
  const auto& p = report.config;
  std::cout << fmt::format("{} {} {} scenes ({}), proposer {}: GSR {:.1f}% ({}/{}), CR {:.1f}%, VCR {:.1f}%, fitness {:.3f}\n",
                           p.protocol, p.protocol == "domestic" ? std::string("") : fmt::format("n={}", p.objects),
                           p.scenes, report.backend, p.proposer, 100 * report.gsr(), report.successes, report.attempts,
                           100 * report.cr(), 100 * report.vcr(), report.fitness());
  if (p.protocol == "domestic") {
    for (const auto& [kind, t] : report.per_furniture) {
      std::cout << fmt::format("  {:<12} GSR {:.1f}% ({}/{}), CR {:.1f}%, VCR {:.1f}%\n", kind, 100 * t.gsr(), t.successes,
                               t.attempts, 100 * t.cr(), 100 * t.vcr());
    }
  }
  for (const auto& [outcome, n] : report.outcomes) std::cout << fmt::format("  {:<20} {}\n", outcome, n);
  if (p.executor == "arm") {
    const auto arm = report.to_json()["arm"];
    std::cout << fmt::format("  arm: {} of {} planned grasps reachable ({:.1f}%); executed: {} turned, {} flipped\n",
                             arm["reachable"].get<int>(), arm["planned"].get<int>(),
                             100 * arm["reachable_share"].get<double>(), arm["executed_turned"].get<int>(),
                             arm["executed_flipped"].get<int>());
  }
}

/// The proposers side by side: one line each, the same scenes.
void print_comparison(const std::vector<graspd::bench::ProtocolReport>& reports) {
  std::cout << fmt::format("\nsame scenes (seed {}), one row per proposer:\n", reports.front().config.seed);
  std::cout << fmt::format("  {:<10} {:>16} {:>7} {:>7} {:>8}", "proposer", "GSR", "CR", "VCR", "fitness");
  std::set<std::string> kinds;
  if (reports.front().config.protocol == "domestic")
    for (const auto& r : reports)
      for (const auto& [kind, t] : r.per_furniture) kinds.insert(kind);
  for (const auto& kind : kinds) std::cout << fmt::format(" {:>16}", kind);
  std::cout << "\n";
  for (const auto& r : reports) {
    std::cout << fmt::format("  {:<10} {:>16} {:>6.1f}% {:>6.1f}% {:>8.3f}", r.config.proposer,
                             fmt::format("{:.1f}% ({}/{})", 100 * r.gsr(), r.successes, r.attempts), 100 * r.cr(),
                             100 * r.vcr(), r.fitness());
    for (const auto& kind : kinds) {
      const auto t = r.per_furniture.find(kind);
      std::cout << fmt::format(" {:>16}", t == r.per_furniture.end() ? std::string("-")
                                                                      : fmt::format("{:.1f}% ({}/{})", 100 * t->second.gsr(),
                                                                                    t->second.successes, t->second.attempts));
    }
    std::cout << "\n";
  }
}

/// Runs the protocol once per proposer on the same scenes (same seed) and reports each, then, for
/// several, a table of them side by side. --json: one report, or an object keyed by proposer;
/// --report: one folder, or one sub-folder per proposer.
int run_protocol(graspd::bench::ProtocolConfig p, std::vector<std::string> proposers, bool in_process,
                 const graspd::bench::LiveOptions& live, bool spawn, const std::string& config_file,
                 const std::string& json_out, const std::string& report_dir) {
  const graspd::Config config = graspd::load_config(config_file);
  if (proposers.empty()) proposers.push_back(config.inference.proposer);
  for (auto it = proposers.begin(); it != proposers.end(); ++it) {
    if (std::find(proposers.begin(), it, *it) != it) {
      std::cerr << "graspd-bench: --proposer names '" << *it << "' twice (each proposer runs once on the scenes)\n";
      return 2;
    }
  }
  const bool several = proposers.size() > 1;
  for (const auto& made : {graspd::formats::make_output_dir(report_dir), graspd::formats::make_parent_dir(json_out)}) {
    if (!made) {
      std::cerr << "graspd-bench: " << made.error() << "\n";
      return 2;
    }
  }
  std::vector<graspd::bench::ProtocolReport> reports;
  nlohmann::json j;
  for (const auto& proposer : proposers) {
    p.proposer = proposer;
    std::string dir = report_dir;
    if (several && !dir.empty()) {
      dir += "/" + proposer;
      if (const auto made = graspd::formats::make_output_dir(dir); !made) {
        std::cerr << "graspd-bench: " << made.error() << "\n";
        return 2;
      }
    }
    reports.push_back(run_one(p, config, in_process, live, spawn, config_file, dir));
    print_summary(reports.back());
    (several ? j[proposer] : j) = reports.back().to_json();
    if (reports.back().interrupted) {
      std::cerr << "interrupted: the figures cover the attempts made so far\n";
      break;
    }
  }
  if (!json_out.empty()) {
    std::ofstream out(json_out);
    out << j.dump(2) << "\n";
    if (!out) std::cerr << "graspd-bench: cannot write " << json_out << "\n";
  }
  if (several) print_comparison(reports);
  return reports.back().interrupted ? 130 : 0;
}

/// Writes a benchmark's JSON report where --json asked for it (nowhere when empty); 1 when it cannot.
int write_report(const nlohmann::json& r, const std::string& json_out) {
  return graspd::bench::write_json_report(r, json_out);
}

int ik_benchmark(const graspd::bench::IkBenchmarkOptions& options, const std::string& json_out) {
  const nlohmann::json r = graspd::bench::run_ik_benchmark(options);
  const auto& t = r["time_ms"];
  std::cout << fmt::format("IK, {} ({}, {} joints), {} random reachable poses, {:.1f} ms budget, tolerance {:g} m and "
                           "rad, each solved from the middle of the joint ranges\n",
                           r["robot"].get<std::string>(), r["chain"].get<std::string>(), r["dof"].get<int>(),
                           r["poses"].get<int>(), r["time_budget_ms"].get<double>(), r["tolerance"].get<double>())
            << fmt::format("  solved {} ({:.2f} %), no solution {}, out of reach {}; attempts per pose {:.2f}\n",
                           r["solved"].get<int>(), 100.0 * r["success_rate"].get<double>(), r["no_solution"].get<int>(),
                           r["out_of_reach"].get<int>(), r["attempts_mean"].get<double>())
            << fmt::format("  time per solve: mean {:.3f} ms, p50 {:.3f} ms, p99 {:.3f} ms, max {:.3f} ms\n",
                           t["mean"].get<double>(), t["p50"].get<double>(), t["p99"].get<double>(),
                           t["max"].get<double>())
            << "  machine: " << machine_description() << "\n";
  return write_report(r, json_out);
}

int arm_benchmark(const graspd::bench::ArmBenchmarkOptions& options, const std::string& config_file,
                  const std::string& proposer, const std::string& planner, const std::string& json_out) {
  graspd::Config config = graspd::load_config(config_file);
  if (!proposer.empty()) config.inference.proposer = proposer;
  if (!planner.empty()) config.planner.arm.planner = planner;
  const nlohmann::json r = graspd::bench::run_arm_benchmark(options, config);
  const auto line = [](const nlohmann::json& t) {
    return fmt::format("p50 {:.1f} ms, p99 {:.1f} ms, max {:.1f} ms (n = {})", t["p50"].get<double>(),
                       t["p99"].get<double>(), t["max"].get<double>(), t["count"].get<size_t>());
  };
  std::cout << fmt::format("arm planning, {} protocol, {} scenes (seed {}), one noisy frame each, proposer {}, top {} "
                           "grasps in {:.2f} s ({:.2f} s each at most), {}, {} threads\n",
                           r["protocol"].get<std::string>(), r["scenes"].get<int>(), r["seed"].get<uint64_t>(),
                           r["proposer"].get<std::string>(), r["top_k"].get<int>(), r["time_budget_s"].get<double>(),
                           r["grasp_time_budget_s"].get<double>(), r["planner"].get<std::string>(),
                           r["threads"].get<int>());
  const auto group = [&](const std::string& name, const nlohmann::json& g) {
    std::cout << fmt::format("  {}: {} frames, {} grasps planned, {} reachable ({:.1f} %), frames with a reachable "
                             "grasp {}\n",
                             name, g["frames"].get<int>(), g["planned"].get<int>(), g["reachable"].get<int>(),
                             100.0 * g["reachable_share"].get<double>(), g["frames_with_reachable"].get<int>());
    std::string statuses;
    for (const auto& [status, n] : g["statuses"].items()) {
      statuses += fmt::format("{}{} {}", statuses.empty() ? "" : ", ", status, n.get<int>());
    }
    std::cout << "    outcomes: " << statuses << "\n"
              << "    planning per grasp: " << line(g["planning_ms"]) << "\n"
              << "    per reachable grasp: " << line(g["planning_ms_reachable"]) << "\n"
              << "      IK and straight lines " << line(g["lines_ms"]) << "\n"
              << "      to the pre-grasp pose " << line(g["transit_ms"]) << " (OMPL for " << g["used_ompl"].get<int>()
              << "), simplifying " << line(g["simplify_ms"]) << "\n"
              << "    planner stage per frame: " << line(g["planner_stage_ms"]) << "; its collision world "
              << line(g["arm_world_ms"]) << "\n"
              << "    pipeline per frame (perception, inference, planner): " << line(g["pipeline_ms"]) << "\n";
  };
  group("all", r);
  if (r.contains("per_kind") && r["per_kind"].size() > 1) {
    for (const auto& [kind, g] : r["per_kind"].items()) group(kind, g);
  }
  if (r.contains("planners")) {
    std::cout << fmt::format("  OMPL's benchmarking on {} queries the straight motion could not take, {} runs of at "
                             "most {:.2f} s per planner and query, no simplification:\n",
                             r["compared_queries"].get<int>(), r["compare_runs"].get<int>(),
                             r["compare_time_s"].get<double>());
    for (const auto& [name, p] : r["planners"].items()) {
      std::cout << fmt::format("    {:<11} solved {:>4} of {:>4} ({:5.1f} %), time {}\n", name, p["solved"].get<int>(),
                               p["runs"].get<int>(), 100.0 * p["solved_share"].get<double>(), line(p["time_ms"]));
    }
  }
  std::cout << "  machine: " << machine_description() << "\n";
  return write_report(r, json_out);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graspd-bench: benchmarks graspd: latency through a live daemon over DDS, and the thesis's\n"
               "grasping protocols through graspd and graspd-mockrobot --serve over DDS (or --in-process)."};
  app.set_version_flag("--version", std::string("graspd ") + graspd::version());
  app.require_subcommand(1);
  auto* lat = app.add_subcommand("latency", "send frames one at a time; report end-to-end and per-stage p50/p99");
  uint32_t domain = 0;
  std::string depth, camera;
  int frames = 100, warmup = 5;
  bool as_json = false;
  lat->add_option("--domain", domain, "DDS domain id of the running graspd")->check(CLI::Range(0, 232));
  std::string service;
  graspd::add_service_option(*lat, service);
  lat->add_option("--depth", depth, "16-bit PNG (mm) or float TIFF (m)")->required()->check(CLI::ExistingFile);
  lat->add_option("--camera", camera, "camera JSON")->required()->check(CLI::ExistingFile);
  lat->add_option("--frames", frames, "frames to time")->check(CLI::PositiveNumber);
  lat->add_option("--warmup", warmup, "frames sent first and not timed")->check(CLI::NonNegativeNumber);
  lat->add_flag("--json", as_json, "print the report as JSON (keys p50_ms, p99_ms)");
  bool over_ros2 = false;
  lat->add_flag("--ros2", over_ros2,
                "send the frames as a ROS 2 camera (sensor_msgs Image + CameraInfo, pose on /tf_static) and time "
                "until the PoseArray (graspd needs ros2.enabled: --config deploy/ros2.yaml)");
  auto* run = app.add_subcommand("run", "run a benchmark protocol (thesis §4.4.1) and report GSR, CR, VCR, fitness");
  graspd::bench::ProtocolConfig protocol;
  bool in_process = false, no_noise = false;
  std::string json_out, config_file;
  run->add_option("--protocol", protocol.protocol, "tabletop (thesis §4.4.1) or domestic (tables, shelves, sideboards; §5.4)")
      ->check(CLI::IsMember({"tabletop", "domestic"}));
  run->add_option("--objects", protocol.objects, "objects per tabletop scene (thesis: 1 and 5; domestic: Poisson of the support area)")->check(CLI::Range(1, 20));
  run->add_option("--scenes", protocol.scenes, "scenes")->check(CLI::PositiveNumber);
  run->add_option("--seed", protocol.seed, "scenes, cameras and noise are deterministic per seed");
  std::vector<std::string> proposers;
  run->add_option("--proposer", proposers,
                  "gpnet (GP-net+, the model of --config's inference.gpnet), analytic or random; several "
                  "(gpnet,analytic,random) run one after another on the same scenes and are compared (default: "
                  "the configuration's inference.proposer)")
      ->delimiter(',')
      ->check(CLI::IsMember({"gpnet", "analytic", "random"}));
  run->add_option("--config", config_file, "graspd YAML configuration for perception, inference, planner")
      ->check(CLI::ExistingFile);
  run->add_option("--object-set", protocol.object_set,
                  "draw the objects from this folder: mesh files (.obj/.stl/.ply) or one folder per object with its "
                  "mesh, or a URDF naming its collision and visual meshes as pybullet's and YCB's (default: the "
                  "procedural shapes)")
      ->check(CLI::ExistingDirectory);
  run->add_option("--object-scaling", protocol.object_scaling,
                  "for --object-set: none (keep sizes, as YCB), gripper_fit (EGAD: fit the gripper), width_range "
                  "(6-10 cm wide, GP-net's training objects)")
      ->check(CLI::IsMember({"none", "gripper_fit", "width_range"}));
  run->add_option("--max-failures", protocol.max_consecutive_failures,
                  "next scene after this many consecutive failures (default: the thesis's 2 tabletop, 5 domestic)")
      ->check(CLI::PositiveNumber);
  run->add_flag("--in-process", in_process, "call the libraries directly instead of the live service");
  run->add_option("--executor", protocol.executor,
                  "gripper: the thesis's free-flying gripper; arm: the robot (planner.arm.robot) stands at the "
                  "table or furniture, sees with its head camera and follows the planned trajectory (graspd must "
                  "plan the arm: planner.arm.enabled, which --spawn sets)")
      ->check(CLI::IsMember({"gripper", "arm"}));
  run->add_option("--base-clearance", protocol.base_clearance,
                  "--executor arm: m the robot's base keeps from the table or the furniture")
      ->check(CLI::NonNegativeNumber);
  int views = 3;
  run->add_option("--views", views,
                  "--executor arm: where the robot comes to stand, its head first looks over the workspace in K "
                  "views that graspd keeps in its map (perception.map kept; --spawn sets it) before the attempt's "
                  "frame; 0: one frame per attempt, in its own map")
      ->check(CLI::Range(0, 12));
  graspd::bench::LiveOptions live;
  bool spawn = false;
  run->add_option("--domain", live.domain_id, "DDS domain of graspd and graspd-mockrobot --serve")->check(CLI::Range(0, 232));
  graspd::add_service_option(*run, live.service);
  run->add_option("--timeout", live.timeout_s, "seconds to wait for the service, the mock robot and each answer")
      ->check(CLI::PositiveNumber);
  run->add_flag("--spawn", spawn, "start graspd and graspd-mockrobot --serve (beside this binary) for the run");
  run->add_flag("--no-noise", no_noise, "exact depth images");
  run->add_option("--json", json_out, "write the report as JSON (keys gsr, cr, vcr, fitness, attempts)");
  std::string report_dir;
  run->add_option("--report", report_dir, "write a Markdown report with figures into this folder");
  auto* ik = app.add_subcommand("ik", "inverse kinematics on random reachable poses: success rate and time per solve");
  graspd::bench::IkBenchmarkOptions ik_options;
  ik_options.robot = graspd::kinematics::default_robot_path();
  std::string ik_json;
  ik->add_option("--robot", ik_options.robot, "robot description YAML (default: the shipped TIAGo-like robot)")
      ->check(CLI::ExistingFile);
  ik->add_option("--base-link", ik_options.base_link,
                 "solve for the chain from this link instead of the planning group's base (torso_lift_link: the "
                 "arm alone)");
  ik->add_option("--poses", ik_options.poses, "random reachable poses")->check(CLI::PositiveNumber);
  double budget_ms = 5;
  ik->add_option("--budget-ms", budget_ms, "time for one solve, restarts included (TRAC-IK: 5 ms)")
      ->check(CLI::PositiveNumber);
  ik->add_option("--tolerance", ik_options.tolerance, "position (m) and orientation (rad) tolerance")
      ->check(CLI::PositiveNumber);
  ik->add_option("--seed", ik_options.seed, "the poses and the restarts are deterministic per seed");
  ik->add_option("--json", ik_json, "also write the report as JSON");
  auto* arm = app.add_subcommand("arm", "plan the arm's motion for the best grasps of benchmark scenes: reachability, "
                                       "planning time per grasp, the planner stage's time per frame");
  graspd::bench::ArmBenchmarkOptions arm_options;
  std::string arm_json, arm_config, arm_proposer, arm_planner;
  arm->add_option("--protocol", arm_options.protocol, "tabletop or domestic")
      ->check(CLI::IsMember({"tabletop", "domestic"}));
  arm->add_option("--scenes", arm_options.scenes, "scenes, one frame each")->check(CLI::PositiveNumber);
  arm->add_option("--objects", arm_options.objects, "tabletop: objects per scene")->check(CLI::PositiveNumber);
  arm->add_option("--seed", arm_options.seed, "the scenes are the protocol's of this seed");
  arm->add_option("--config", arm_config, "graspd YAML configuration (planner.arm is switched on)")
      ->check(CLI::ExistingFile);
  arm->add_option("--proposer", arm_proposer, "replaces inference.proposer (gpnet, analytic, random)");
  arm->add_option("--planner", arm_planner, "replaces planner.arm.planner (RRTConnect, RRT, BiTRRT, KPIECE1, ...)");
  arm->add_option("--compare-planners", arm_options.compare_planners,
                  "also run OMPL's benchmarking of these planners on every query the straight motion could not take "
                  "(RRTConnect RRT BiTRRT KPIECE1 LBKPIECE1 PRM)");
  arm->add_option("--compare-runs", arm_options.compare_runs, "runs per planner and query")->check(CLI::PositiveNumber);
  arm->add_option("--compare-time", arm_options.compare_time_s, "s per run")->check(CLI::PositiveNumber);
  arm->add_option("--ompl-log", arm_options.ompl_log, "write OMPL's benchmark log (of the last query) here");
  arm->add_option("--json", arm_json, "also write the report as JSON");
  graspd::bench_cli::StressOptions stress;
  const auto stress_commands = graspd::bench_cli::add_stress_commands(app, stress);
  CLI11_PARSE(app, argc, argv);
  graspd::install_shutdown_handlers();
  ik_options.time_budget_s = budget_ms / 1e3;
  protocol.noise = !no_noise;
  protocol.views = views;
  try {
    if (*lat) return latency(domain, service, depth, camera, frames, warmup, as_json, over_ros2);
    if (*ik) return ik_benchmark(ik_options, ik_json);
    if (*arm) return arm_benchmark(arm_options, arm_config, arm_proposer, arm_planner, arm_json);
    if (*run) return run_protocol(protocol, proposers, in_process, live, spawn, config_file, json_out, report_dir);
    if (*stress_commands.overload) return graspd::bench_cli::run_overload(stress);
    if (*stress_commands.chaos) return graspd::bench_cli::run_chaos(stress);
    if (*stress_commands.soak) return graspd::bench_cli::run_soak(stress);
    if (*stress_commands.pool) return graspd::bench_cli::run_pool(stress);
  } catch (const std::exception& e) {
    std::cerr << "graspd-bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
