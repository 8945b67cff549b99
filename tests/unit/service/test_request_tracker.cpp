// The daemon's bookkeeping of requests in flight (service/request_tracker.hpp): each request gets
// exactly one answer, whether a result, a worker failure, a timeout or shutdown.
#include <algorithm>
#include <chrono>
#include <vector>

#include <gtest/gtest.h>

#include "graspd/service/request_tracker.hpp"

namespace graspd::service {
namespace {

using Clock = RequestTracker::Clock;
using Seconds = std::chrono::duration<double>;

const Clock::time_point kT0 = Clock::time_point() + std::chrono::hours(1);

/// kT0 + s seconds.
Clock::time_point at(double s) { return kT0 + std::chrono::duration_cast<Clock::duration>(Seconds(s)); }

std::vector<uint64_t> ids(const std::vector<RequestTracker::Request>& requests) {
  std::vector<uint64_t> out;
  for (const auto& r : requests) out.push_back(r.id);
  std::sort(out.begin(), out.end());
  return out;
}

TEST(StageOf, NamesMapToStages) {
  EXPECT_EQ(stage_of("perception"), Stage::Perception);
  EXPECT_EQ(stage_of("inference"), Stage::Inference);
  EXPECT_EQ(stage_of("planner"), Stage::Planner);
  EXPECT_EQ(stage_of("daemon"), Stage::Daemon);
  EXPECT_EQ(stage_of("mystery"), Stage::Daemon);
  EXPECT_EQ(stage_of(""), Stage::Daemon);
}

// add records the request with its deadline and stamp, starting at the daemon; an id already in
// flight is refused and the original kept.
TEST(RequestTracker, AddAndDuplicate) {
  RequestTracker t;
  EXPECT_TRUE(t.add(7, kT0, Seconds(2.0), 12, 34));
  EXPECT_TRUE(t.contains(7));
  EXPECT_EQ(t.in_flight(), 1u);
  EXPECT_FALSE(t.add(7, at(1), Seconds(9.0)));
  EXPECT_EQ(t.in_flight(), 1u);

  const auto r = t.complete(7);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->id, 7u);
  EXPECT_EQ(r->stage, Stage::Daemon);
  EXPECT_EQ(r->received, kT0);
  EXPECT_EQ(r->deadline, kT0 + std::chrono::seconds(2));  // the first add's, not the duplicate's
  EXPECT_EQ(r->stamp_sec, 12);
  EXPECT_EQ(r->stamp_nanosec, 34u);
}

// A request is answered once: a second (late or duplicate) completion finds nothing.
TEST(RequestTracker, CompleteOnceThenNothing) {
  RequestTracker t;
  t.add(1, kT0, Seconds(5.0));
  t.add(2, kT0, Seconds(5.0));
  EXPECT_TRUE(t.complete(1).has_value());
  EXPECT_FALSE(t.complete(1).has_value());
  EXPECT_FALSE(t.complete(99).has_value());  // never added
  EXPECT_EQ(t.in_flight(), 1u);
  EXPECT_TRUE(t.contains(2));
  // Once answered, the id may be used again.
  EXPECT_TRUE(t.add(1, kT0, Seconds(5.0)));
}

// Stages only move forward: a late report from an earlier worker does not move it back.
TEST(RequestTracker, AdvanceOnlyForward) {
  RequestTracker t;
  t.add(1, kT0, Seconds(5.0));
  t.advance(1, Stage::Inference);
  t.advance(1, Stage::Perception);
  t.advance(1, Stage::Daemon);
  t.advance(42, Stage::Planner);  // unknown id: ignored
  EXPECT_EQ(t.in_flight(), 1u);
  EXPECT_EQ(t.complete(1)->stage, Stage::Inference);
}

// When the inference worker dies, every request it holds or has not yet reached is lost; requests
// already with the planner are not.
TEST(RequestTracker, FailUpToTakesStagesAtOrBefore) {
  RequestTracker t;
  t.add(10, kT0, Seconds(5.0));  // daemon
  t.add(11, kT0, Seconds(5.0));
  t.advance(11, Stage::Perception);
  t.add(12, kT0, Seconds(5.0));
  t.advance(12, Stage::Inference);
  t.add(13, kT0, Seconds(5.0));
  t.advance(13, Stage::Planner);

  const auto failed = t.fail_up_to(Stage::Inference);
  EXPECT_EQ(ids(failed), (std::vector<uint64_t>{10, 11, 12}));
  EXPECT_EQ(t.in_flight(), 1u);
  EXPECT_TRUE(t.contains(13));
  // Each failed request got its one answer: completing it now finds nothing.
  EXPECT_FALSE(t.complete(12).has_value());
  EXPECT_TRUE(t.fail_up_to(Stage::Perception).empty());
  EXPECT_EQ(ids(t.fail_up_to(Stage::Planner)), (std::vector<uint64_t>{13}));
}

// A pool of inference workers: a dead worker takes only the requests assigned to it that have not
// passed it to the planner; the other worker's and the planner's are kept.
TEST(RequestTracker, FailAssignedTakesOnlyThatWorkersRequestsNotYetPastIt) {
  RequestTracker t;
  constexpr uint64_t kA = 0xa, kB = 0xb;
  for (uint64_t id : {20, 21, 22, 23, 24}) t.add(id, kT0, Seconds(5.0));
  t.assign(20, kA);  // still at the daemon
  t.assign(21, kA);
  t.advance(21, Stage::Inference);
  t.assign(22, kA);
  t.advance(22, Stage::Planner);  // A is done with it
  t.assign(23, kB);
  t.advance(23, Stage::Inference);
  // 24: not assigned
  EXPECT_EQ(t.assigned_to(kA), 3u);
  EXPECT_EQ(t.assigned_to(kB), 1u);
  EXPECT_EQ(t.assigned_to(0), 1u);

  EXPECT_EQ(ids(t.fail_assigned(kA)), (std::vector<uint64_t>{20, 21}));
  EXPECT_EQ(t.assigned_to(kA), 1u);
  EXPECT_TRUE(t.contains(22));
  EXPECT_TRUE(t.contains(23));
  EXPECT_TRUE(t.contains(24));
  EXPECT_TRUE(t.fail_assigned(kA).empty());
  EXPECT_EQ(t.complete(23)->inference, kB);
}

// Requests past their deadline (deadline <= now) expire; the others stay.
TEST(RequestTracker, ExpireByDeadline) {
  RequestTracker t;
  t.add(1, kT0, Seconds(1.0));
  t.add(2, kT0, Seconds(3.0));
  t.add(3, at(0.5), Seconds(0.5));  // deadline kT0 + 1 s
  EXPECT_TRUE(t.expire(at(0.99)).empty());
  EXPECT_EQ(ids(t.expire(at(1.0))), (std::vector<uint64_t>{1, 3}));
  EXPECT_EQ(t.in_flight(), 1u);
  EXPECT_TRUE(t.expire(at(2.0)).empty());
  EXPECT_EQ(ids(t.expire(at(10.0))), (std::vector<uint64_t>{2}));
  EXPECT_EQ(t.in_flight(), 0u);
}

// Shutdown takes everything, once.
TEST(RequestTracker, DrainTakesEverything) {
  RequestTracker t;
  t.add(5, kT0, Seconds(1.0));
  t.add(6, kT0, Seconds(1.0));
  t.advance(6, Stage::Planner);
  EXPECT_EQ(ids(t.drain()), (std::vector<uint64_t>{5, 6}));
  EXPECT_EQ(t.in_flight(), 0u);
  EXPECT_TRUE(t.drain().empty());
}

}  // namespace
}  // namespace graspd::service
