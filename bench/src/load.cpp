#include "graspd/bench/load.hpp"

#include <cstdio>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "graspd/common/latency.hpp"
#include "graspd/formats/files.hpp"
#include "graspd/sim/episode.hpp"

namespace graspd::bench {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

/// What one sending client saw of its own requests.
struct Sent {
  Clock::time_point at;
  bool answered = false;
};

struct Sender {
  std::unordered_map<uint64_t, Sent> requests;
  std::unordered_set<uint64_t> unanswered;  ///< of requests: what claim() still asks for
  std::vector<std::pair<uint64_t, formats::Result>> answers;  ///< in arrival order
  std::vector<Clock::time_point> answered_at;
  uint64_t send_failed = 0;  ///< frames Client::send could not publish
  std::vector<std::string> errors;  ///< the first few of those, and what ended the client early
};

constexpr size_t kErrorsKept = 4;

void note_error(Sender& me, const std::string& what) {
  if (me.errors.size() < kErrorsKept) me.errors.push_back(what);
}

void add_to_second(LoadSecond& s, const std::string& status) {
  if (status == "ok") ++s.ok;
  else if (status == "skipped") ++s.skipped;
  else if (status == "unavailable") ++s.refused;
  else ++s.other;
}

/// The report of a finished run: what each sender sent and got back, and what the watcher saw
/// published (`seen`: answers by request id).
LoadReport tally(const std::vector<Sender>& senders, const std::unordered_map<uint64_t, int>& seen,
                 const std::string& watcher_error, Clock::time_point start, double duration_s) {
  LoadReport report;
  report.duration_s = duration_s;
  report.seconds.resize(static_cast<size_t>(duration_s) + 1);
  std::set<uint64_t> sent_ids;
  for (const auto& me : senders) {
    report.send_failed += me.send_failed;
    for (const auto& e : me.errors) report.errors.push_back(e);
    for (const auto& [id, sent] : me.requests) {
      sent_ids.insert(id);
      ++report.sent;
      const auto second = static_cast<size_t>(Seconds(sent.at - start).count());
      if (second < report.seconds.size()) ++report.seconds[second].sent;
      if (!sent.answered) ++report.lost;
    }
    for (size_t i = 0; i < me.answers.size(); ++i) {
      const auto& [id, r] = me.answers[i];
      ++report.answered;
      ++report.by_status[r.status];
      const auto& sent = me.requests.at(id);
      const auto second = static_cast<size_t>(Seconds(sent.at - start).count());
      if (second < report.seconds.size()) add_to_second(report.seconds[second], r.status);
      if (r.ok) {
        const double ms = std::chrono::duration<double, std::milli>(me.answered_at[i] - sent.at).count();
        report.ok_latency_ms.push_back(ms);
        if (second < report.seconds.size()) report.seconds[second].ok_latency_ms.push_back(ms);
      } else if (report.examples.size() < 8) {
        report.examples.push_back(r.status + ": " + r.message);
      }
    }
  }
  if (!watcher_error.empty()) report.errors.push_back(watcher_error);
  for (const auto& [id, n] : seen) {
    if (!sent_ids.count(id)) {
      ++report.foreign;
    } else if (n > 1) {
      report.duplicated += static_cast<uint64_t>(n - 1);
    }
  }
  return report;
}

}  // namespace

std::string machine_description() {
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpu, line)) {
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores";
}

int write_json_report(const nlohmann::json& report, const std::string& path) {
  if (path.empty()) return 0;
  std::ofstream out(path);
  out << report.dump(2) << "\n";
  if (!out) {
    std::fprintf(stderr, "graspd-bench: cannot write %s\n", path.c_str());
    return 1;
  }
  return 0;
}

std::vector<formats::DepthRequest> scene_frames(const std::string& protocol, uint64_t seed, int count, bool noise) {
  sim::EpisodeConfig config;
  config.protocol = sim::parse_protocol(protocol);
  config.noise = noise;
  const PinholeCamera camera = sim::thesis_camera();
  std::vector<formats::DepthRequest> frames;
  for (int scene = 0; static_cast<int>(frames.size()) < count; ++scene) {
    sim::Episode episode(config, seed, scene);
    for (int view = 0; view < 3 && static_cast<int>(frames.size()) < count; ++view) {
      const auto frame = episode.next_frame();
      formats::DepthRequest req;
      req.depth = formats::depth_to_millimetres(frame.image.depth);
      req.camera = formats::camera_info(camera, frame.T_world_camera);  // world = base, as the free gripper's
      frames.push_back(std::move(req));
    }
  }
  return frames;
}

nlohmann::json LoadReport::to_json() const {
  nlohmann::json per_second = nlohmann::json::array();
  for (const auto& s : seconds) {
    per_second.push_back({{"sent", s.sent}, {"ok", s.ok}, {"skipped", s.skipped}, {"refused", s.refused},
                          {"other", s.other}});
  }
  return {{"sent", sent},
          {"send_failed", send_failed},
          {"errors", errors},
          {"answered", answered},
          {"lost", lost},
          {"duplicated", duplicated},
          {"foreign", foreign},
          {"by_status", by_status},
          {"duration_s", duration_s},
          {"ok_latency_ms", {{"p50", quantile(ok_latency_ms, 0.5)}, {"p99", quantile(ok_latency_ms, 0.99)},
                             {"max", quantile(ok_latency_ms, 1.0)}, {"n", ok_latency_ms.size()}}},
          {"per_second", per_second},
          {"examples", examples}};
}

LoadReport run_load(const LoadOptions& options, const std::function<void(double)>& tick,
                    const std::atomic<bool>* stop) {
  if (options.frames.empty()) throw std::invalid_argument("run_load: no frames to send");
  if (options.clients < 1 || !(options.fps > 0)) throw std::invalid_argument("run_load: need clients >= 1, fps > 0");

  // The watcher first: it must see the first answer.
  client::Client watcher(options.domain, options.config_xml, options.service);
  if (auto ready = watcher.wait_ready(std::chrono::seconds(30)); !ready) throw std::runtime_error(ready.error());
  std::vector<std::unique_ptr<client::Client>> clients;
  for (int i = 0; i < options.clients; ++i) {
    clients.push_back(std::make_unique<client::Client>(options.domain, options.config_xml, options.service));
    if (auto ready = clients.back()->wait_ready(std::chrono::seconds(30)); !ready) {
      throw std::runtime_error(ready.error());
    }
  }

  std::atomic<bool> sending{true}, watching{true};
  std::mutex seen_mutex;
  std::unordered_map<uint64_t, int> seen;  // every answer published, by request id
  std::string watcher_error;  // what ended the watcher early: its count of answers is incomplete
  std::thread watch_thread([&] {
    try {
      watcher.watch(
          [&](const formats::Result& r) {
            std::lock_guard<std::mutex> lock(seen_mutex);
            ++seen[r.request_id];
            return true;
          },
          [&] { return !watching.load(); });
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(seen_mutex);
      watcher_error = std::string("the watching client stopped: ") + e.what();
    }
  });

  const auto start = Clock::now();
  const auto period = std::chrono::duration_cast<Clock::duration>(Seconds(1.0 / options.fps));
  std::vector<Sender> senders(clients.size());
  std::vector<std::thread> threads;
  for (size_t c = 0; c < clients.size(); ++c) {
    threads.emplace_back([&, c] {
      client::Client& cl = *clients[c];
      Sender& me = senders[c];
      // A client that fails reports why; it never takes the process down (std::terminate).
      try {
        auto claim = [&] {
          for (auto it = me.unanswered.begin(); it != me.unanswered.end();) {
            auto r = cl.wait_result(*it, Seconds(0));
            if (!r) {
              ++it;
              continue;
            }
            me.requests.at(*it).answered = true;
            me.answers.emplace_back(*it, std::move(*r));
            me.answered_at.push_back(Clock::now());
            it = me.unanswered.erase(it);
          }
        };
        size_t k = c;  // each client starts at another frame
        // Clients are spread over the period so that their frames do not arrive in bursts.
        auto next = start + period * static_cast<int64_t>(c) / static_cast<int64_t>(clients.size());
        while (sending.load()) {
          formats::DepthRequest req = options.frames[k++ % options.frames.size()];
          if (options.stream_ids) req.stream_id = "client-" + std::to_string(c);
          std::this_thread::sleep_until(next);
          if (!sending.load()) break;
          std::optional<uint64_t> id;
          try {
            id = cl.send(req);
            me.requests[*id] = {Clock::now(), false};
            me.unanswered.insert(*id);
          } catch (const std::runtime_error& e) {
            ++me.send_failed;
            note_error(me, std::string("not sent: ") + e.what());
          }
          next += period;
          while (Clock::now() + std::chrono::milliseconds(2) < next ||
                 (options.closed_loop && id && !me.requests[*id].answered && sending.load())) {
            claim();
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
          }
          next = std::max(next, Clock::now());
        }
        const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(options.drain);
        while (!me.unanswered.empty() && Clock::now() < deadline) {
          claim();
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
      } catch (const std::exception& e) {
        note_error(me, std::string("client ") + std::to_string(c) + " stopped: " + e.what());
      }
    });
  }

  auto join_all = [&] {
    sending = false;
    for (auto& t : threads) t.join();
    // Late duplicates would come within a moment of the last answer.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    watching = false;
    watch_thread.join();
  };
  const auto end_of_sending = start + std::chrono::duration_cast<Clock::duration>(options.duration);
  try {
    while (Clock::now() < end_of_sending && !(stop && stop->load())) {
      if (tick) tick(Seconds(Clock::now() - start).count());
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  } catch (...) {
    join_all();  // a joinable std::thread destroyed would end the process
    throw;
  }
  const double duration_s = Seconds(Clock::now() - start).count();
  join_all();

  std::lock_guard<std::mutex> lock(seen_mutex);
  return tally(senders, seen, watcher_error, start, duration_s);
}

}  // namespace graspd::bench
