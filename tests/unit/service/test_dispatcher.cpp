// The daemon's dispatcher without DDS: admission, the line of waiting frames, which inference
// worker of a pool serves each request, the answers to requests a lost worker held, timeouts, and
// exactly one answer for each request. The workers are remote ones that joined by heartbeats.
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "graspd/service/dispatcher.hpp"

namespace graspd::service {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

struct TestFrame {
  int32_t sec = 0;
  int32_t stamp_sec() const { return sec; }
  uint32_t stamp_nanosec() const { return 0; }
};

/// Request `id` of `stream`, stamped `sec`, offered to the dispatcher; `made` counts the frames
/// the dispatcher had made (an admitted request's).
void admit(Dispatcher<TestFrame>& d, uint64_t id, const std::string& stream, int32_t sec,
           const std::string& not_ready, Clock::time_point now, int* made = nullptr) {
  d.admit(id, stream, sec, 0,
          [&] {
            if (made) ++*made;
            return TestFrame{sec};
          },
          not_ready, now);
}

/// A service whose three stages all join from elsewhere, two inference workers among them.
struct Pool {
  ServiceConfig config;
  Supervisor workers;
  Clock::time_point t0 = Clock::now();

  static ServiceConfig remote_only() {
    ServiceConfig c;
    c.workers = {};
    c.max_in_flight = 6;
    c.pipeline_depth = 2;
    c.request_timeout_s = 1.0;
    return c;
  }
  explicit Pool(Supervisor::WorkerFailed failed = [](const WorkerSlot&, const std::string&) {})
      : config(remote_only()), workers(config, WorkerLaunch{}, "here", std::move(failed)) {
    join("perception", 1);
    join("inference", 0xa);
    join("inference", 0xb);
    join("planner", 3);
  }
  /// A heartbeat of the worker `instance` (which joins with its first).
  void join(const std::string& worker, uint64_t instance) { beat(worker, instance, t0); }
  void beat(const std::string& worker, uint64_t instance, Clock::time_point at) {
    WorkerHeartbeat h;
    h.worker = worker;
    h.host = "elsewhere";
    h.pid = static_cast<int32_t>(1000 + instance);
    h.instance = instance;
    h.connected = true;
    workers.on_heartbeat(h, at);
  }
};

struct Record {
  std::vector<ErrorAnswer> answers;
  std::vector<std::pair<uint64_t, uint64_t>> handed;  ///< (request, inference worker)
  std::string hand_error;                             ///< what the next hand answers

  Dispatcher<TestFrame>::Answer answer() {
    return [this](const ErrorAnswer& a) { answers.push_back(a); };
  }
  Dispatcher<TestFrame>::Hand hand() {
    return [this](uint64_t id, const TestFrame&, uint64_t inference) {
      handed.emplace_back(id, inference);
      return hand_error;
    };
  }
  static Dispatcher<TestFrame>::Name name() {
    return [](uint64_t id) { return "request " + std::to_string(id); };
  }
};

TEST(Dispatcher, RefusesWhatItCannotServeAndANewerFrameOfAStreamReplacesTheOneWaiting) {
  Pool pool;
  Record r;
  Dispatcher<TestFrame> d(pool.config, r.answer(), r.hand(), Record::name());
  const auto now = pool.t0;
  int made = 0;
  admit(d, 1, "", 11, "worker planner is restarting", now, &made);
  ASSERT_EQ(r.answers.size(), 1u);
  EXPECT_EQ(r.answers[0].code, Refusal::Unavailable);
  EXPECT_EQ(r.answers[0].message, "graspd is not ready: worker planner is restarting");
  EXPECT_EQ(r.answers[0].stamp_sec, 11);
  EXPECT_FALSE(r.answers[0].received);

  admit(d, 2, "head", 12, "", now, &made);
  admit(d, 2, "", 12, "", now, &made);
  ASSERT_EQ(r.answers.size(), 2u);
  EXPECT_EQ(r.answers[1].code, Refusal::InvalidFrame);
  EXPECT_EQ(r.answers[1].message, "request id 2 is already in flight");

  admit(d, 3, "head", 13, "", now, &made);  // replaces 2
  ASSERT_EQ(r.answers.size(), 3u);
  EXPECT_EQ(r.answers[2].id, 2u);
  EXPECT_EQ(r.answers[2].code, Refusal::Skipped);
  EXPECT_EQ(r.answers[2].message,
            "skipped: replaced by request 3, a newer frame of stream 'head', before graspd could serve it");
  EXPECT_EQ(d.waiting(), 1u);
  EXPECT_EQ(d.skipped(), 1u);
  EXPECT_EQ(made, 2) << "only the admitted requests' frames are made (2 and 3)";

  // Up to service.max_in_flight (6) held; then frames of no stream are refused, while a stream's
  // newer frame still replaces its waiting one.
  for (uint64_t id = 10; id < 15; ++id) admit(d, id, "", 0, "", now);
  EXPECT_EQ(d.held(), 6u);
  admit(d, 20, "", 0, "", now, &made);
  ASSERT_EQ(r.answers.size(), 4u);
  EXPECT_EQ(r.answers[3].id, 20u);
  EXPECT_EQ(r.answers[3].code, Refusal::Unavailable);
  EXPECT_NE(r.answers[3].message.find("graspd is overloaded: it holds 6 requests"), std::string::npos);
  EXPECT_EQ(made, 2) << "a refused request's frame is not made";
  admit(d, 21, "head", 0, "", now);
  EXPECT_EQ(r.answers.back().id, 3u);
  EXPECT_EQ(r.answers.back().code, Refusal::Skipped);
  EXPECT_EQ(d.held(), 6u);
  EXPECT_TRUE(r.handed.empty());  // nothing dispatched yet
}

TEST(Dispatcher, HandsFramesToTheLeastLoadedInferenceWorkerWhileThePipelineHasRoom) {
  Pool pool;
  Record r;
  Dispatcher<TestFrame> d(pool.config, r.answer(), r.hand(), Record::name());
  bool ready = true;
  const auto is_ready = [&] { return ready; };
  for (uint64_t id = 1; id <= 6; ++id) admit(d, id, "", 0, "", pool.t0);
  d.dispatch(pool.workers, is_ready, pool.t0);
  // Two per inference worker (service.pipeline_depth), alternating between them, oldest first.
  ASSERT_EQ(r.handed.size(), 4u);
  std::map<uint64_t, int> per_worker;
  for (size_t k = 0; k < r.handed.size(); ++k) {
    EXPECT_EQ(r.handed[k].first, k + 1);
    ++per_worker[r.handed[k].second];
  }
  EXPECT_EQ(per_worker[0xa], 2);
  EXPECT_EQ(per_worker[0xb], 2);
  EXPECT_EQ(d.in_flight(), 4u);
  EXPECT_EQ(d.waiting(), 2u);

  // A result frees room for the next; not while graspd is not ready.
  ASSERT_TRUE(d.complete(1));
  EXPECT_FALSE(d.complete(1));  // a late second answer finds nothing
  ready = false;
  d.dispatch(pool.workers, is_ready, pool.t0);
  EXPECT_EQ(r.handed.size(), 4u);
  ready = true;
  d.dispatch(pool.workers, is_ready, pool.t0);
  ASSERT_EQ(r.handed.size(), 5u);
  EXPECT_EQ(r.handed[4].first, 5u);
  EXPECT_EQ(r.handed[4].second, r.handed[0].second);  // where request 1 was: the one with room

  // A frame that cannot be handed on is answered, and the next one goes.
  ASSERT_TRUE(d.complete(2));
  r.hand_error = "the write blocked";
  d.dispatch(pool.workers, is_ready, pool.t0);
  ASSERT_EQ(r.answers.size(), 1u);
  EXPECT_EQ(r.answers[0].id, 6u);
  EXPECT_EQ(r.answers[0].code, Refusal::Unavailable);
  EXPECT_EQ(r.answers[0].message, "could not hand the frame to perception: the write blocked");
  EXPECT_TRUE(r.answers[0].received);
  EXPECT_EQ(d.held(), 3u);
}

TEST(Dispatcher, ALostWorkerTakesItsRequestsWithItAndEachIsAnsweredOnce) {
  Record r;
  Dispatcher<TestFrame>* dispatcher = nullptr;
  Pool pool([&](const WorkerSlot& w, const std::string& how) { dispatcher->worker_failed(w, how); });
  Dispatcher<TestFrame> d(pool.config, r.answer(), r.hand(), Record::name());
  dispatcher = &d;
  for (uint64_t id = 1; id <= 4; ++id) admit(d, id, "", 0, "", pool.t0);
  d.dispatch(pool.workers, [] { return true; }, pool.t0);
  ASSERT_EQ(r.handed.size(), 4u);
  // Request 1 has reached the planner; the others are still at perception or inference.
  d.advance(1, Stage::Planner);

  // One inference worker of the pool is lost: only the requests assigned to it that had not
  // passed it are answered.
  const uint64_t lost = r.handed[1].second;
  const auto later = pool.t0 + milliseconds(3500);
  pool.beat("perception", 1, later);
  pool.beat("inference", lost == 0xa ? 0xb : 0xa, later);
  pool.beat("planner", 3, later);
  pool.workers.supervise(later);
  std::vector<uint64_t> failed;
  for (const auto& a : r.answers) {
    EXPECT_EQ(a.code, Refusal::WorkerFailed);
    EXPECT_NE(a.message.find("worker inference on elsewhere"), std::string::npos) << a.message;
    EXPECT_NE(a.message.find("while the request was in flight"), std::string::npos) << a.message;
    failed.push_back(a.id);
  }
  std::vector<uint64_t> expected;
  for (const auto& [id, worker] : r.handed) {
    if (worker == lost && id != 1) expected.push_back(id);
  }
  EXPECT_EQ(failed, expected);
  EXPECT_EQ(d.in_flight(), 4u - expected.size());
  // Those answered are gone: a late result for them finds nothing.
  for (uint64_t id : expected) EXPECT_FALSE(d.complete(id));
}

TEST(Dispatcher, RequestsPastTheirDeadlineAreAnsweredWhereverTheyAreAndShutdownAnswersTheRest) {
  Pool pool;
  Record r;
  Dispatcher<TestFrame> d(pool.config, r.answer(), r.hand(), Record::name());
  for (uint64_t id = 1; id <= 5; ++id) admit(d, id, "", 0, "", pool.t0);
  d.dispatch(pool.workers, [] { return true; }, pool.t0);  // 4 in flight, 1 waiting
  admit(d, 6, "", 0, "", pool.t0 + milliseconds(900));
  d.expire(pool.t0 + milliseconds(1100));  // request_timeout_s 1.0
  ASSERT_EQ(r.answers.size(), 5u);
  int in_pipeline = 0, waited = 0;
  for (const auto& a : r.answers) {
    EXPECT_EQ(a.code, Refusal::Timeout);
    if (a.received) {
      ++in_pipeline;
      EXPECT_EQ(a.message, "no result within 1 s (service.request_timeout_s)");
    } else {
      ++waited;
      EXPECT_EQ(a.id, 5u);
      EXPECT_NE(a.message.find("it waited for the pipeline all that time"), std::string::npos);
    }
  }
  EXPECT_EQ(in_pipeline, 4);
  EXPECT_EQ(waited, 1);
  EXPECT_EQ(d.held(), 1u);
  d.drain("graspd is shutting down");
  ASSERT_EQ(r.answers.size(), 6u);
  EXPECT_EQ(r.answers.back().id, 6u);
  EXPECT_EQ(r.answers.back().code, Refusal::Unavailable);
  EXPECT_EQ(r.answers.back().message, "graspd is shutting down");
  EXPECT_EQ(d.held(), 0u);
}

}  // namespace
}  // namespace graspd::service
