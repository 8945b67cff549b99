#include "graspd/bench/chaos.hpp"

#include <signal.h>

#include <cmath>
#include <optional>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

namespace graspd::bench {
namespace {

using Clock = std::chrono::steady_clock;

const formats::WorkerInfo* worker_of(const formats::StatusInfo& s, const std::string& name) {
  for (const auto& w : s.workers) {
    if (w.name == name) return &w;
  }
  return nullptr;
}

/// The fault loop, called from run_load's tick: one fault at a time, each followed by recovery.
class Monkey {
 public:
  Monkey(const ChaosOptions& options, client::Client& observer)
      : options_(options), observer_(observer), rng_(options.seed), start_(Clock::now()) {}

  /// `more`: a new fault may start (none once the load has ended). Times are the monkey's own
  /// (from its start), also while run_load waits for the last answers and calls no tick.
  void tick(bool more) {
    const double t = std::chrono::duration<double>(Clock::now() - start_).count();
    auto status = observer_.status(std::chrono::milliseconds(0));
    if (!status) return;
    if (!current_) {
      if (more && t >= next_at_ && status->ready) inject(t, *status);
      return;
    }
    ChaosFault& f = faults_.back();
    if (hang_until_ && t >= *hang_until_) {
      ::kill(f.pid, SIGCONT);  // ESRCH when graspd already killed it: nothing to resume
      hang_until_.reset();
      recover_from_ = t;
    }
    const auto* w = worker_of(*status, f.worker);
    if (w && w->pid != 0 && w->pid != f.pid && !f.replaced) {
      f.replaced = true;
      restarted_at_ = t;
    }
    const bool worker_back = w && w->state == "running" && (f.replaced || f.kind == "hang");
    if (!hang_until_ && worker_back && status->ready) {
      f.ready_after_s = t - recover_from_;
      f.restart_to_ready_s = f.replaced ? t - restarted_at_ : 0;
      spdlog::info("chaos: {} {} (pid {}): ready again {:.2f} s later{}", f.kind, f.worker, f.pid, f.ready_after_s,
                   f.replaced ? fmt::format(", {:.2f} s after the restart", f.restart_to_ready_s) : "");
      current_ = false;
      next_at_ = t + std::uniform_real_distribution<double>(options_.gap_min_s, options_.gap_max_s)(rng_);
    }
  }

  bool busy() const { return current_; }

  std::vector<ChaosFault> finish() {
    if (current_) faults_.back().ready_after_s = NAN;
    if (hang_until_) ::kill(faults_.back().pid, SIGCONT);
    return faults_;
  }

 private:
  void inject(double t, const formats::StatusInfo& status) {
    std::uniform_int_distribution<size_t> pick_worker(0, options_.workers.size() - 1);
    std::uniform_int_distribution<size_t> pick_kind(0, options_.kinds.size() - 1);
    ChaosFault f;
    f.at_s = t;
    f.worker = options_.workers[pick_worker(rng_)];
    f.kind = options_.kinds[pick_kind(rng_)];
    const auto* w = worker_of(status, f.worker);
    if (!w || w->pid <= 0) return;
    f.pid = w->pid;
    recover_from_ = t;
    if (f.kind == "kill") {
      ::kill(f.pid, SIGKILL);
    } else if (f.kind == "term") {
      ::kill(f.pid, SIGTERM);
    } else {
      f.hang_s = std::uniform_real_distribution<double>(options_.hang_min_s, options_.hang_max_s)(rng_);
      ::kill(f.pid, SIGSTOP);
      hang_until_ = t + f.hang_s;
    }
    spdlog::info("chaos: {} {} (pid {}){}", f.kind, f.worker, f.pid,
                 f.kind == "hang" ? fmt::format(" for {:.1f} s", f.hang_s) : "");
    faults_.push_back(f);
    current_ = true;
  }

  const ChaosOptions& options_;
  client::Client& observer_;
  std::mt19937_64 rng_;
  std::vector<ChaosFault> faults_;
  bool current_ = false;
  Clock::time_point start_;
  double next_at_ = 1.0, recover_from_ = 0, restarted_at_ = 0;
  std::optional<double> hang_until_;
};

}  // namespace

bool ChaosReport::recovered() const {
  for (const auto& f : faults) {
    if (std::isnan(f.ready_after_s)) return false;
  }
  return true;
}

nlohmann::json ChaosReport::to_json() const {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& f : faults) {
    list.push_back({{"at_s", f.at_s}, {"worker", f.worker}, {"kind", f.kind}, {"pid", f.pid}, {"hang_s", f.hang_s},
                    {"replaced", f.replaced},
                    {"ready_after_s", std::isnan(f.ready_after_s) ? nlohmann::json() : nlohmann::json(f.ready_after_s)},
                    {"restart_to_ready_s", f.restart_to_ready_s}});
  }
  return {{"load", load.to_json()}, {"faults", list}, {"recovered", recovered()}};
}

ChaosReport run_chaos(const ChaosOptions& options) {
  if (options.workers.empty() || options.kinds.empty()) throw std::invalid_argument("run_chaos: no workers or kinds");
  client::Client observer(options.load.domain, options.load.config_xml, options.load.service);
  if (auto ready = observer.wait_ready(std::chrono::seconds(30)); !ready) throw std::runtime_error(ready.error());
  Monkey monkey(options, observer);
  ChaosReport report;
  report.load = run_load(options.load, [&](double) { monkey.tick(true); });
  // Recovery from the last fault may come after the sending ended: watch for it, no new faults.
  const auto after = Clock::now();
  while (monkey.busy() && Clock::now() - after < std::chrono::seconds(30)) {
    monkey.tick(false);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  report.faults = monkey.finish();
  return report;
}

}  // namespace graspd::bench
