// LogLimiter (common/log_limiter.hpp): one message per period, and the count of those held back.
#include <gtest/gtest.h>

#include "graspd/common/log_limiter.hpp"

namespace graspd {
namespace {

TEST(LogLimiter, LetsOnePerPeriodThroughAndCountsTheRest) {
  using namespace std::chrono_literals;
  LogLimiter limit;
  const auto t0 = LogLimiter::Clock::time_point{} + 100s;
  uint64_t held_back = 99;
  ASSERT_TRUE(limit.allow(t0, 5s, held_back));
  EXPECT_EQ(held_back, 0u);
  EXPECT_FALSE(limit.allow(t0 + 1s, 5s, held_back));
  EXPECT_FALSE(limit.allow(t0 + 4s, 5s, held_back));
  ASSERT_TRUE(limit.allow(t0 + 5s, 5s, held_back));
  EXPECT_EQ(held_back, 2u);
  ASSERT_TRUE(limit.allow(t0 + 20s, 5s, held_back));
  EXPECT_EQ(held_back, 0u);
}

}  // namespace
}  // namespace graspd
