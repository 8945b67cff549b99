#include "graspd/bench/soak.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graspd/common/latency.hpp"

namespace graspd::bench {
namespace {

struct Sample {
  double t_s = 0;
  std::map<std::string, ProcessUsage> usage;  ///< by process name
};

/// The smallest value in [from, to]: the floor of a process's memory, which frame-sized buffers
/// mapped for a moment do not lift (they come and go by the megabyte every second).
double floor_in(const std::vector<Sample>& samples, const std::string& name, double from, double to, bool fds) {
  std::vector<double> v;
  for (const auto& s : samples) {
    if (s.t_s < from || s.t_s > to) continue;
    auto it = s.usage.find(name);
    if (it == s.usage.end() || it->second.fds < 0) continue;
    v.push_back(fds ? it->second.fds : it->second.rss_mb);
  }
  return v.empty() ? NAN : *std::min_element(v.begin(), v.end());
}

void write_csv(const std::string& path, const std::vector<Sample>& samples, const std::vector<std::string>& names,
               const LoadReport& load) {
  std::ofstream out(path);
  out << "t_s";
  for (const auto& n : names) out << "," << n << "_rss_mb," << n << "_fds";
  out << ",sent,ok,skipped,refused,other,ok_p50_ms,ok_p99_ms\n";
  for (const auto& s : samples) {
    out << fmt::format("{:.1f}", s.t_s);
    for (const auto& n : names) {
      auto it = s.usage.find(n);
      if (it == s.usage.end() || it->second.fds < 0) {
        out << ",,";
      } else {
        out << fmt::format(",{:.2f},{}", it->second.rss_mb, it->second.fds);
      }
    }
    const auto second = static_cast<size_t>(s.t_s);
    if (second < load.seconds.size()) {
      const auto& l = load.seconds[second];
      out << fmt::format(",{},{},{},{},{}", l.sent, l.ok, l.skipped, l.refused, l.other);
      if (l.ok_latency_ms.empty()) {
        out << ",,";
      } else {
        out << fmt::format(",{:.1f},{:.1f}", quantile(l.ok_latency_ms, 0.5), quantile(l.ok_latency_ms, 0.99));
      }
    } else {
      out << ",,,,,,,";
    }
    out << "\n";
  }
}

/// Two panels: each process's resident memory (MB) and the served frames' latency per second
/// (p50, p99), over minutes; the end of the warm-up marked.
void write_plot(const std::string& path, const std::vector<Sample>& samples, const std::vector<std::string>& names,
                const LoadReport& load, double warmup_s) {
  const int W = 1200, H = 800, left = 90, right = 220, top = 40, gap = 70;
  const int panel_h = (H - top - gap - 50) / 2;
  cv::Mat3b img(H, W, cv::Vec3b(255, 255, 255));
  const double t_end = samples.empty() ? 1.0 : std::max(1.0, samples.back().t_s);
  const cv::Scalar colours[] = {{200, 0, 0}, {0, 140, 0}, {0, 0, 220}, {160, 0, 160}, {0, 140, 200}};
  auto x_of = [&](double t) { return left + static_cast<int>((W - left - right) * t / t_end); };

  auto panel = [&](int y0, const std::string& title, double lo, double hi,
                   const std::vector<std::pair<std::string, std::vector<cv::Point2d>>>& series) {
    if (!(hi > lo)) hi = lo + 1;
    auto y_of = [&](double v) { return y0 + panel_h - static_cast<int>(panel_h * (v - lo) / (hi - lo)); };
    cv::rectangle(img, {left, y0}, {W - right, y0 + panel_h}, {0, 0, 0}, 1);
    cv::putText(img, title, {left, y0 - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
    for (int i = 0; i <= 4; ++i) {
      const double v = lo + (hi - lo) * i / 4;
      cv::putText(img, fmt::format("{:.1f}", v), {5, y_of(v) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1,
                  cv::LINE_AA);
      cv::line(img, {left, y_of(v)}, {W - right, y_of(v)}, {225, 225, 225}, 1);
    }
    if (warmup_s < t_end) cv::line(img, {x_of(warmup_s), y0}, {x_of(warmup_s), y0 + panel_h}, {150, 150, 150}, 1);
    for (size_t k = 0; k < series.size(); ++k) {
      const auto& pts = series[k].second;
      const cv::Scalar c = colours[k % 5];
      for (size_t i = 1; i < pts.size(); ++i) {
        cv::line(img, {x_of(pts[i - 1].x), y_of(pts[i - 1].y)}, {x_of(pts[i].x), y_of(pts[i].y)}, c, 1, cv::LINE_AA);
      }
      cv::putText(img, series[k].first, {W - right + 10, y0 + 20 + 22 * static_cast<int>(k)}, cv::FONT_HERSHEY_SIMPLEX,
                  0.5, c, 1, cv::LINE_AA);
    }
  };

  std::vector<std::pair<std::string, std::vector<cv::Point2d>>> rss, latency;
  double rss_lo = 1e9, rss_hi = 0;
  for (const auto& n : names) {
    std::vector<cv::Point2d> pts;
    for (const auto& s : samples) {
      auto it = s.usage.find(n);
      if (it == s.usage.end() || it->second.fds < 0) continue;
      pts.emplace_back(s.t_s, it->second.rss_mb);
      rss_lo = std::min(rss_lo, it->second.rss_mb);
      rss_hi = std::max(rss_hi, it->second.rss_mb);
    }
    rss.emplace_back(n, pts);
  }
  std::vector<cv::Point2d> p50, p99;
  double lat_hi = 0;
  for (size_t i = 0; i < load.seconds.size(); ++i) {
    const auto& l = load.seconds[i].ok_latency_ms;
    if (l.empty()) continue;
    p50.emplace_back(static_cast<double>(i), quantile(l, 0.5));
    p99.emplace_back(static_cast<double>(i), quantile(l, 0.99));
    lat_hi = std::max(lat_hi, p99.back().y);
  }
  latency.emplace_back("p50", p50);
  latency.emplace_back("p99", p99);
  panel(top, "resident memory per process [MB]", 0, rss_hi * 1.1, rss);
  panel(top + panel_h + gap, "latency of the served frames [ms], per second sent", 0, lat_hi * 1.1, latency);
  for (int i = 0; i <= 5; ++i) {
    const double t = t_end * i / 5;
    cv::putText(img, fmt::format("{:.1f} min", t / 60), {x_of(t) - 25, H - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                {0, 0, 0}, 1, cv::LINE_AA);
  }
  (void)rss_lo;
  cv::imwrite(path, img);
}

}  // namespace

ProcessUsage process_usage(int pid) {
  ProcessUsage u;
  u.rss_mb = NAN;
  if (pid <= 0) return u;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) u.rss_mb = std::stod(line.substr(6)) / 1024.0;  // kB
  }
  if (std::isnan(u.rss_mb)) return u;
  std::error_code ec;
  int fds = 0;
  for (auto it = std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    ++fds;
  }
  u.fds = ec ? -1 : fds;
  return u;
}

nlohmann::json SoakReport::to_json() const {
  nlohmann::json procs = nlohmann::json::array();
  for (const auto& p : processes) {
    procs.push_back({{"name", p.name}, {"rss_start_mb", p.rss_start_mb}, {"rss_end_mb", p.rss_end_mb},
                     {"rss_growth_pct", p.growth_pct}, {"fds_start", p.fds_start}, {"fds_end", p.fds_end},
                     {"restarts", p.restarts}});
  }
  return {{"load", load.to_json()}, {"processes", procs}, {"window_s", window_s}, {"errors", errors}};
}

SoakReport run_soak(const SoakOptions& options) {
  client::Client observer(options.load.domain, options.load.config_xml, options.load.service);
  if (auto ready = observer.wait_ready(std::chrono::seconds(30)); !ready) throw std::runtime_error(ready.error());
  const auto first = observer.status(std::chrono::seconds(1));
  std::map<std::string, uint32_t> restarts_at_start;
  for (const auto& w : first->workers) restarts_at_start[w.name] = w.restarts;

  std::vector<Sample> samples;
  std::vector<std::string> names;
  if (options.daemon_pid > 0) names.push_back("graspd");
  for (const auto& w : first->workers) names.push_back(w.name);
  double next_sample = 0;
  std::map<std::string, uint32_t> restarts_now = restarts_at_start;
  SoakReport report;
  report.load = run_load(options.load, [&](double t) {
    if (t < next_sample) return;
    next_sample += 1.0;
    Sample s;
    s.t_s = t;
    if (options.daemon_pid > 0) s.usage["graspd"] = process_usage(options.daemon_pid);
    if (auto status = observer.status(std::chrono::milliseconds(0))) {
      for (const auto& w : status->workers) {
        s.usage[w.name] = process_usage(w.pid);
        restarts_now[w.name] = w.restarts;
      }
    }
    samples.push_back(std::move(s));
  });

  const double end = samples.empty() ? 0 : samples.back().t_s;
  const double usable = std::max(0.0, end - options.warmup_s);
  report.window_s = std::max(std::min(30.0, usable / 2), usable / 10);
  for (const auto& n : names) {
    SoakProcess p;
    p.name = n;
    p.rss_start_mb = floor_in(samples, n, options.warmup_s, options.warmup_s + report.window_s, false);
    p.rss_end_mb = floor_in(samples, n, end - report.window_s, end, false);
    p.growth_pct = 100.0 * (p.rss_end_mb - p.rss_start_mb) / p.rss_start_mb;
    p.fds_start = static_cast<int>(floor_in(samples, n, options.warmup_s, options.warmup_s + report.window_s, true));
    p.fds_end = static_cast<int>(floor_in(samples, n, end - report.window_s, end, true));
    p.restarts = restarts_now[n] - restarts_at_start[n];
    report.processes.push_back(p);
  }
  report.errors = report.load.failures();
  for (const auto& [status, n] : report.load.by_status) {
    if (status != "ok" && status != "skipped") report.errors += n;
  }
  if (!options.csv.empty()) write_csv(options.csv, samples, names, report.load);
  if (!options.png.empty()) write_plot(options.png, samples, names, report.load, options.warmup_s);
  return report;
}

}  // namespace graspd::bench
