#include "stress.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "graspd/bench/chaos.hpp"
#include "graspd/bench/load.hpp"
#include "graspd/bench/soak.hpp"
#include "graspd/common/latency.hpp"
#include "graspd/common/paths.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/service/child_process.hpp"

namespace graspd::bench_cli {
namespace {

/// graspd started beside this binary for one run (--spawn), logging warnings only.
struct SpawnedDaemon {
  SpawnedDaemon(const StressOptions& o, int inference_workers) {
    std::vector<std::string> args = graspd::place_args(o.domain, o.service);
    args.insert(args.end(), {"--log-level", "warn"});
    if (!o.config_file.empty()) args.insert(args.end(), {"--config", o.config_file});
    if (inference_workers > 0) {
      args.push_back("--inference-workers");
      args.push_back(std::to_string(inference_workers));
    }
    std::cerr << "starting graspd on " << graspd::place_text(o.domain, o.service)
              << (inference_workers > 0 ? fmt::format(" with {} inference workers", inference_workers) : "") << "\n";
    process = std::make_unique<service::ChildProcess>(graspd::executable_dir() + "/graspd", args);
  }
  ~SpawnedDaemon() { process->stop(std::chrono::milliseconds(5000)); }
  std::unique_ptr<service::ChildProcess> process;
};

bench::LoadOptions base_load(const StressOptions& o) {
  bench::LoadOptions load;
  load.domain = o.domain;
  load.service = o.service;
  load.clients = o.clients;
  std::cerr << "rendering 12 frames of " << o.protocol << " scenes (seed " << o.seed << ", with sensor noise)\n";
  load.frames = bench::scene_frames(o.protocol, o.seed, 12, true);
  return load;
}

/// The largest resident memory of each process seen during a run (sampled once a second).
struct MemoryWatch {
  client::Client observer;
  int daemon_pid;
  double next = 0;
  std::map<std::string, double> max_mb;
  uint32_t most_held = 0;

  MemoryWatch(const StressOptions& o, int pid) : observer(o.domain, "", o.service), daemon_pid(pid) {}
  void tick(double t) {
    if (t < next) return;
    next = t + 1.0;
    if (daemon_pid > 0) max_mb["graspd"] = std::max(max_mb["graspd"], bench::process_usage(daemon_pid).rss_mb);
    if (auto s = observer.status(std::chrono::milliseconds(0))) {
      most_held = std::max(most_held, s->in_flight);
      for (const auto& w : s->workers) {
        const double mb = bench::process_usage(w.pid).rss_mb;
        if (!std::isnan(mb)) max_mb[w.name] = std::max(max_mb[w.name], mb);
      }
    }
  }
};

std::string rate_line(const std::string& label, double offered, const bench::LoadReport& r,
                      const MemoryWatch& memory) {
  const double d = std::max(r.duration_s, 1e-9);
  std::string mem;
  for (const auto& [name, mb] : memory.max_mb) mem += fmt::format(" {}={:.0f}", name, mb);
  return fmt::format("  {:<5} {:>8.1f} {:>9.2f} {:>10.2f} {:>10.2f} {:>8.2f} {:>9.0f} {:>9.0f} {:>5} {:>5}  {}\n", label,
                     offered, r.count("ok") / d, r.count("skipped") / d, r.count("unavailable") / d,
                     (r.answered - r.count("ok") - r.count("skipped") - r.count("unavailable")) / d,
                     quantile(r.ok_latency_ms, 0.5), quantile(r.ok_latency_ms, 0.99), r.lost, memory.most_held, mem);
}

}  // namespace

StressCommands add_stress_commands(CLI::App& app, StressOptions& o) {
  StressCommands c;
  auto common = [&](CLI::App* cmd) {
    cmd->add_option("--domain", o.domain, "DDS domain id of graspd")->check(CLI::Range(0, 232));
    add_service_option(*cmd, o.service);
    cmd->add_flag("--spawn", o.spawn, "start graspd (beside this binary) for the run");
    cmd->add_option("--config", o.config_file, "graspd's configuration (with --spawn)")->check(CLI::ExistingFile);
    cmd->add_option("--protocol", o.protocol, "scenes the frames come from: tabletop or domestic");
    cmd->add_option("--seed", o.seed, "scene seed (and the chaos's)");
    cmd->add_option("--clients", o.clients, "clients streaming, each its own participant and stream")
        ->check(CLI::Range(1, 64));
    cmd->add_option("--json", o.json_out, "also write the report as JSON");
    cmd->add_option("--inference-workers", o.inference_workers,
                    "with --spawn: inference workers graspd starts (a pool; default: its config's)")
        ->check(CLI::Range(1, 16));
  };
  c.overload = app.add_subcommand(
      "overload", "stream more frames than graspd serves (1x, 2x and 4x its sustainable rate, split over --clients): "
                  "served, skipped and refused per second, latency of the served frames, memory");
  common(c.overload);
  c.overload->add_option("--seconds", o.seconds, "of load per rate")->check(CLI::PositiveNumber);
  c.overload->add_option("--calibrate", o.calibrate_s, "s of one closed-loop stream measuring the sustainable rate")
      ->check(CLI::PositiveNumber);
  c.chaos = app.add_subcommand("chaos", "stream frames while graspd's workers are killed, terminated and hung at "
                                        "random: every request must get exactly one answer");
  common(c.chaos);
  o.fps = 0;
  c.chaos->add_option("--seconds", o.seconds, "of load")->check(CLI::PositiveNumber);
  c.chaos->add_option("--fps", o.fps, "frames per second per client (default 5)")->check(CLI::PositiveNumber);
  c.soak = app.add_subcommand("soak", "stream frames at the rate graspd sustains (each client sends its next frame "
                                      "when the last is answered) for --minutes; sample each process's memory, "
                                      "descriptors and the latency once a second; CSV, PNG plot, growth");
  common(c.soak);
  c.soak->add_option("--minutes", o.minutes, "of load")->check(CLI::PositiveNumber);
  c.soak->add_option("--warmup", o.warmup_s, "s before growth is measured")->check(CLI::NonNegativeNumber);
  c.soak->add_option("--fps", o.fps, "at most this many frames per second per client (default: no cap)")
      ->check(CLI::PositiveNumber);
  c.soak->add_option("--out", o.out_dir, "folder for soak.csv and soak.png (default soak-report)");
  c.pool = app.add_subcommand("pool", "start graspd with each number of inference workers of --sizes in turn and "
                                      "measure what --clients closed-loop streams get from it: frames served per "
                                      "second and their latency; every request must get exactly one answer");
  common(c.pool);
  c.pool->add_option("--seconds", o.seconds, "of load per pool size")->check(CLI::PositiveNumber);
  c.pool->add_option("--sizes", o.pool_sizes, "inference workers of each run (default 1,2,3)")
      ->delimiter(',')
      ->check(CLI::Range(1, 16));
  return c;
}

int run_overload(const StressOptions& o) {
  std::unique_ptr<SpawnedDaemon> daemon;
  if (o.spawn) daemon = std::make_unique<SpawnedDaemon>(o, o.inference_workers);
  const int pid = daemon ? daemon->process->pid() : 0;
  bench::LoadOptions load = base_load(o);

  // The sustainable rate: one stream that sends its next frame as soon as the last is answered.
  bench::LoadOptions calibrate = load;
  calibrate.clients = 1;
  calibrate.closed_loop = true;
  calibrate.fps = 1000;
  calibrate.duration = std::chrono::duration<double>(o.calibrate_s);
  std::cerr << "measuring the sustainable rate (" << o.calibrate_s << " s, one closed-loop stream)\n";
  const auto cal = bench::run_load(calibrate);
  const double sustainable = cal.count("ok") / cal.duration_s;
  if (!(sustainable > 0)) {
    std::cerr << "graspd-bench: no frame was served while calibrating: " << cal.to_json()["examples"].dump() << "\n";
    return 1;
  }
  nlohmann::json report{{"machine", bench::machine_description()},
                        {"sustainable_fps", sustainable},
                        {"calibration", cal.to_json()},
                        {"clients", o.clients}};
  std::cout << fmt::format("overload: sustainable rate {:.2f} fps (one closed-loop stream, p50 {:.0f} ms); "
                           "{} clients, {:.0f} s per rate\n",
                           sustainable, quantile(cal.ok_latency_ms, 0.5), o.clients, o.seconds);
  std::cout << fmt::format("  {:<5} {:>8} {:>9} {:>10} {:>10} {:>8} {:>9} {:>9} {:>5} {:>5}  {}\n", "rate", "fps in",
                           "served/s", "skipped/s", "refused/s", "other/s", "p50 [ms]", "p99 [ms]", "lost", "held",
                           "max RSS [MB]");
  bool ok = true;
  for (const double factor : {1.0, 2.0, 4.0}) {
    load.fps = factor * sustainable / o.clients;
    load.duration = std::chrono::duration<double>(o.seconds);
    MemoryWatch memory(o, pid);
    const auto r = bench::run_load(load, [&](double t) { memory.tick(t); });
    const std::string label = fmt::format("{:.0f}x", factor);
    std::cout << rate_line(label, factor * sustainable, r, memory) << std::flush;
    nlohmann::json j = r.to_json();
    j["factor"] = factor;
    j["offered_fps"] = factor * sustainable;
    j["max_rss_mb"] = memory.max_mb;
    j["most_held"] = memory.most_held;
    report["rates"].push_back(j);
    ok = ok && r.failures() == 0;
    for (const auto& e : r.errors) std::cout << "  " << e << "\n";
  }
  std::cout << "  machine: " << bench::machine_description() << "\n";
  if (!ok) std::cout << "  FAILED: some frame was not sent, lost, answered twice or answered for no request\n";
  return bench::write_json_report(report, o.json_out) != 0 || !ok ? 1 : 0;
}

int run_chaos(const StressOptions& o) {
  std::unique_ptr<SpawnedDaemon> daemon;
  if (o.spawn) daemon = std::make_unique<SpawnedDaemon>(o, o.inference_workers);
  bench::ChaosOptions chaos;
  chaos.load = base_load(o);
  chaos.load.fps = o.fps > 0 ? o.fps : 5;
  chaos.load.duration = std::chrono::duration<double>(o.seconds);
  chaos.load.drain = std::chrono::seconds(30);
  chaos.seed = o.seed;
  std::cerr << fmt::format("chaos: {} clients at {} fps for {} s; faults one at a time\n", o.clients,
                           chaos.load.fps, o.seconds);
  const auto r = bench::run_chaos(chaos);
  std::map<std::string, int> kinds;
  std::vector<double> ready_after, restart_to_ready;
  for (const auto& f : r.faults) {
    ++kinds[f.kind];
    if (!std::isnan(f.ready_after_s)) ready_after.push_back(f.ready_after_s);
    if (f.replaced) restart_to_ready.push_back(f.restart_to_ready_s);
  }
  const auto& l = r.load;
  std::cout << fmt::format("chaos: {:.0f} s, {} faults (kill {}, term {}, hang {})\n", l.duration_s, r.faults.size(),
                           kinds["kill"], kinds["term"], kinds["hang"]);
  std::cout << fmt::format("  requests sent {}, answered {}, lost {}, answered twice {}, foreign {}, not sent {}\n",
                           l.sent, l.answered, l.lost, l.duplicated, l.foreign, l.send_failed);
  for (const auto& e : l.errors) std::cout << "  " << e << "\n";
  std::string statuses;
  for (const auto& [s, n] : l.by_status) statuses += fmt::format(" {} {}", s, n);
  std::cout << "  by status:" << statuses << "\n";
  std::cout << fmt::format("  ready again after a fault: p50 {:.2f} s, max {:.2f} s; after a restart: p50 {:.2f} s, "
                           "max {:.2f} s ({} restarts)\n",
                           quantile(ready_after, 0.5), quantile(ready_after, 1.0), quantile(restart_to_ready, 0.5),
                           quantile(restart_to_ready, 1.0), restart_to_ready.size());
  std::cout << fmt::format("  served frames: p50 {:.0f} ms, p99 {:.0f} ms\n", quantile(l.ok_latency_ms, 0.5),
                           quantile(l.ok_latency_ms, 0.99));
  std::cout << "  machine: " << bench::machine_description() << "\n";
  const bool ok = l.failures() == 0 && r.recovered();
  if (!ok) {
    const char* why = r.recovered() ? "frames not sent, or answers lost or repeated" : "graspd did not recover";
    std::cout << "  FAILED: " << why << "\n";
  }
  nlohmann::json j = r.to_json();
  j["machine"] = bench::machine_description();
  return bench::write_json_report(j, o.json_out) != 0 || !ok ? 1 : 0;
}

int run_soak(const StressOptions& o) {
  std::unique_ptr<SpawnedDaemon> daemon;
  if (o.spawn) daemon = std::make_unique<SpawnedDaemon>(o, o.inference_workers);
  bench::SoakOptions soak;
  soak.load = base_load(o);
  soak.load.closed_loop = true;
  soak.load.fps = o.fps > 0 ? o.fps : 1000;
  soak.load.duration = std::chrono::duration<double>(60.0 * o.minutes);
  soak.warmup_s = o.warmup_s;
  soak.daemon_pid = daemon ? daemon->process->pid() : 0;
  const std::string dir = o.out_dir.empty() ? "soak-report" : o.out_dir;
  std::filesystem::create_directories(dir);
  soak.csv = dir + "/soak.csv";
  soak.png = dir + "/soak.png";
  std::cerr << fmt::format("soak: {} closed-loop clients for {} min (warm-up {} s)\n", o.clients, o.minutes,
                           o.warmup_s);
  const auto r = bench::run_soak(soak);
  const auto& l = r.load;
  std::cout << fmt::format("soak: {:.1f} min, {} frames sent ({:.2f} fps), {} served, errors {}\n", l.duration_s / 60,
                           l.sent, l.sent / l.duration_s, l.count("ok"), r.errors);
  std::cout << fmt::format("  served frames: p50 {:.0f} ms, p99 {:.0f} ms\n", quantile(l.ok_latency_ms, 0.5),
                           quantile(l.ok_latency_ms, 0.99));
  std::cout << fmt::format("  {:<11} {:>13} {:>11} {:>9} {:>10} {:>9}  (floors of {:.0f} s windows)\n", "process",
                           "RSS start MB", "RSS end MB", "growth", "fds", "restarts", r.window_s);
  for (const auto& p : r.processes) {
    std::cout << fmt::format("  {:<11} {:>13.1f} {:>11.1f} {:>8.2f}% {:>4} -> {:<4} {:>8}\n", p.name, p.rss_start_mb,
                             p.rss_end_mb, p.growth_pct, p.fds_start, p.fds_end, p.restarts);
  }
  std::cout << "  samples: " << soak.csv << ", plot: " << soak.png << "\n";
  std::cout << "  machine: " << bench::machine_description() << "\n";
  nlohmann::json j = r.to_json();
  j["machine"] = bench::machine_description();
  return bench::write_json_report(j, o.json_out) != 0 || r.errors > 0 ? 1 : 0;
}

int run_pool(const StressOptions& o) {
  bench::LoadOptions load = base_load(o);
  load.closed_loop = true;
  load.fps = 1000;
  load.duration = std::chrono::duration<double>(o.seconds);
  nlohmann::json report{{"machine", bench::machine_description()}, {"clients", o.clients}, {"seconds", o.seconds}};
  std::cout << fmt::format("pool: {} closed-loop clients, {:.0f} s per pool size\n", o.clients, o.seconds);
  std::cout << fmt::format("  {:<8} {:>9} {:>9} {:>9} {:>6} {:>6}  {}\n", "workers", "served/s", "p50 [ms]",
                           "p99 [ms]", "other", "lost", "served per inference worker");
  bool ok = true;
  for (const int size : o.pool_sizes) {
    SpawnedDaemon daemon(o, size);
    client::Client observer(o.domain, "", o.service);
    if (auto ready = observer.wait_ready(std::chrono::seconds(120)); !ready) {
      std::cerr << "graspd-bench: graspd with " << size << " inference workers did not become ready: " << ready.error()
                << "\n";
      return 1;
    }
    const auto r = bench::run_load(load);
    std::string shares;
    if (auto s = observer.status(std::chrono::seconds(5), true)) {
      for (const auto& w : s->workers)
        if (w.name == "inference") shares += fmt::format(" {}", w.frames_served);
    }
    const double d = std::max(r.duration_s, 1e-9);
    std::cout << fmt::format("  {:<8} {:>9.2f} {:>9.0f} {:>9.0f} {:>6} {:>6} {}\n", size, r.count("ok") / d,
                             quantile(r.ok_latency_ms, 0.5), quantile(r.ok_latency_ms, 0.99),
                             r.answered - r.count("ok"), r.lost, shares)
              << std::flush;
    for (const auto& e : r.errors) std::cout << "  " << e << "\n";
    nlohmann::json j = r.to_json();
    j["inference_workers"] = size;
    j["served_fps"] = r.count("ok") / d;
    report["sizes"].push_back(j);
    ok = ok && r.failures() == 0;
  }
  std::cout << "  machine: " << bench::machine_description() << "\n";
  if (!ok) std::cout << "  FAILED: some frame was not sent, lost, answered twice or answered for no request\n";
  return bench::write_json_report(report, o.json_out) != 0 || !ok ? 1 : 0;
}

}  // namespace graspd::bench_cli
