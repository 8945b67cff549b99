// Nearest-rank percentiles and the sliding latency window (common/latency.hpp).
#include <vector>

#include <gtest/gtest.h>

#include "graspd/common/latency.hpp"

namespace graspd {
namespace {

TEST(Quantile, EmptyIsZero) {
  EXPECT_DOUBLE_EQ(quantile({}, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(quantile({}, 0.99), 0.0);
}

// Nearest rank: the ceil(p n)-th smallest value (1-based), clamped to [1, n]; input order is irrelevant.
TEST(Quantile, NearestRankOnKnownData) {
  std::vector<double> values;
  for (int i = 100; i >= 1; --i) values.push_back(i);  // 1..100, reversed
  EXPECT_DOUBLE_EQ(quantile(values, 0.5), 50.0);
  EXPECT_DOUBLE_EQ(quantile(values, 0.99), 99.0);
  EXPECT_DOUBLE_EQ(quantile(values, 1.0), 100.0);
  EXPECT_DOUBLE_EQ(quantile(values, 0.0), 1.0);  // rank 0 clamps to the smallest

  // Five samples: p50 -> rank ceil(2.5) = 3, p99 -> rank 5.
  const std::vector<double> five{40, 10, 50, 20, 30};
  EXPECT_DOUBLE_EQ(quantile(five, 0.5), 30.0);
  EXPECT_DOUBLE_EQ(quantile(five, 0.99), 50.0);
  EXPECT_DOUBLE_EQ(quantile(five, 0.1), 10.0);   // rank ceil(0.5) = 1
  EXPECT_DOUBLE_EQ(quantile(five, 0.21), 20.0);  // rank ceil(1.05) = 2
}

TEST(Quantile, SingleValue) {
  EXPECT_DOUBLE_EQ(quantile({7.5}, 0.5), 7.5);
  EXPECT_DOUBLE_EQ(quantile({7.5}, 0.99), 7.5);
}

TEST(LatencyWindow, EmptyIsZero) {
  const LatencyWindow w(8);
  EXPECT_EQ(w.size(), 0u);
  EXPECT_DOUBLE_EQ(w.percentile(0.5), 0.0);
  EXPECT_DOUBLE_EQ(w.percentile(0.99), 0.0);
}

TEST(LatencyWindow, PercentilesOfHeldSamples) {
  LatencyWindow w(16);
  for (double ms : {5.0, 1.0, 4.0, 2.0, 3.0}) w.add(ms);
  EXPECT_EQ(w.size(), 5u);
  EXPECT_DOUBLE_EQ(w.percentile(0.5), 3.0);
  EXPECT_DOUBLE_EQ(w.percentile(0.99), 5.0);
}

// Beyond its capacity the window keeps only the newest samples: an old outlier is forgotten.
TEST(LatencyWindow, ForgetsSamplesBeyondCapacity) {
  LatencyWindow w(4);
  w.add(1000.0);  // the oldest sample, an outlier
  for (double ms : {1.0, 2.0, 3.0}) w.add(ms);
  EXPECT_DOUBLE_EQ(w.percentile(0.99), 1000.0);
  w.add(4.0);  // overwrites the outlier
  EXPECT_EQ(w.size(), 4u);
  EXPECT_DOUBLE_EQ(w.percentile(0.99), 4.0);
  EXPECT_DOUBLE_EQ(w.percentile(0.5), 2.0);

  // Many more samples: the size stays at capacity and only the last four count.
  for (int i = 0; i < 100; ++i) w.add(10.0 + i);
  EXPECT_EQ(w.size(), 4u);
  EXPECT_DOUBLE_EQ(w.percentile(0.0), 106.0);
  EXPECT_DOUBLE_EQ(w.percentile(1.0), 109.0);
}

}  // namespace
}  // namespace graspd
