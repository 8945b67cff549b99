// The daemon's line of frames waiting for the pipeline: one per stream, newest wins, oldest turn first.
#include <gtest/gtest.h>

#include "graspd/service/frame_queue.hpp"

namespace graspd::service {
namespace {

using Queue = FrameQueue<int>;
using Clock = Queue::Clock;

Queue::Entry entry(uint64_t id, const std::string& stream, Clock::time_point deadline = Clock::time_point::max()) {
  return {id, stream, Clock::now(), deadline, static_cast<int>(id) * 10};
}

TEST(FrameQueue, ANewerFrameOfAStreamReplacesTheWaitingOneAndKeepsItsTurn) {
  Queue q;
  EXPECT_FALSE(q.push(entry(1, "left")));
  EXPECT_FALSE(q.push(entry(2, "right")));
  auto replaced = q.push(entry(3, "left"));
  ASSERT_TRUE(replaced);
  EXPECT_EQ(replaced->id, 1u);
  EXPECT_EQ(replaced->frame, 10);
  EXPECT_EQ(q.size(), 2u);
  EXPECT_TRUE(q.waiting("left"));
  EXPECT_FALSE(q.contains(1));
  EXPECT_TRUE(q.contains(3));
  // "left" came first: its newest frame goes first.
  EXPECT_EQ(q.pop()->id, 3u);
  EXPECT_FALSE(q.waiting("left"));
  EXPECT_EQ(q.pop()->id, 2u);
  EXPECT_FALSE(q.pop());
}

TEST(FrameQueue, FramesWithoutAStreamAreNeverReplaced) {
  Queue q;
  EXPECT_FALSE(q.push(entry(1, "")));
  EXPECT_FALSE(q.push(entry(2, "")));
  EXPECT_FALSE(q.waiting(""));
  EXPECT_EQ(q.size(), 2u);
  EXPECT_EQ(q.pop()->id, 1u);
  EXPECT_EQ(q.pop()->id, 2u);
}

TEST(FrameQueue, AStreamWhoseFrameLeftTheLineJoinsAtTheBack) {
  Queue q;
  q.push(entry(1, "a"));
  q.push(entry(2, "b"));
  EXPECT_EQ(q.pop()->id, 1u);
  EXPECT_FALSE(q.push(entry(3, "a")));  // nothing of "a" waits any more: no replacement
  EXPECT_EQ(q.pop()->id, 2u);
  EXPECT_EQ(q.pop()->id, 3u);
}

TEST(FrameQueue, ExpiredFramesLeaveTheLineAndTheirStreamCanWaitAgain) {
  Queue q;
  const auto now = Clock::now();
  q.push(entry(1, "a", now - std::chrono::seconds(1)));
  q.push(entry(2, "b", now + std::chrono::seconds(10)));
  q.push(entry(3, "", now));
  const auto expired = q.expire(now);
  ASSERT_EQ(expired.size(), 2u);
  EXPECT_EQ(expired[0].id, 1u);
  EXPECT_EQ(expired[1].id, 3u);
  EXPECT_FALSE(q.waiting("a"));
  EXPECT_FALSE(q.push(entry(4, "a")));
  EXPECT_EQ(q.drain().size(), 2u);
  EXPECT_TRUE(q.empty());
}

}  // namespace
}  // namespace graspd::service
