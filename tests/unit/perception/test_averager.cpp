// nan-mean averaging over the recent frames of a stream (perception/frame_averager.hpp).
#include <chrono>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "graspd/perception/frame_averager.hpp"

namespace graspd::perception {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

cv::Mat1f constant(float value, int rows = 4, int cols = 5) { return cv::Mat1f(rows, cols, value); }

Clock::time_point at(double seconds) {
  return Clock::time_point() + std::chrono::duration_cast<Clock::duration>(Seconds(seconds));
}

// frames = 1 turns averaging off: the input comes back as it is and nothing is held.
TEST(FrameAverager, OneFrameReturnsInputUnchanged) {
  FrameAverager avg(1, Seconds(2.0));
  const cv::Mat1f a = constant(1.0f);
  const cv::Mat1f b = constant(3.0f);
  EXPECT_EQ(cv::countNonZero(avg.add("cam", a, at(0.0)) != a), 0);
  const cv::Mat1f out = avg.add("cam", b, at(0.1));
  EXPECT_EQ(cv::countNonZero(out != b), 0);
  EXPECT_EQ(avg.held("cam"), 0u);
}

// frames = 3: each pixel is the mean of the frames that have a reading there.
TEST(FrameAverager, NanMeanOverThreeFrames) {
  FrameAverager avg(3, Seconds(2.0));
  cv::Mat1f a = constant(1.0f), b = constant(2.0f), c = constant(6.0f);
  a(0, 0) = kNaN;  // only b and c see (0, 0)
  a(1, 1) = b(1, 1) = c(1, 1) = kNaN;  // nobody sees (1, 1)

  const cv::Mat1f first = avg.add("cam", a, at(0.0));
  EXPECT_FLOAT_EQ(first(0, 1), 1.0f);  // a single frame stands alone
  const cv::Mat1f second = avg.add("cam", b, at(0.1));
  EXPECT_FLOAT_EQ(second(0, 1), 1.5f);
  const cv::Mat1f mean = avg.add("cam", c, at(0.2));
  EXPECT_EQ(avg.held("cam"), 3u);
  EXPECT_FLOAT_EQ(mean(2, 3), 3.0f);   // (1 + 2 + 6) / 3
  EXPECT_FLOAT_EQ(mean(0, 0), 4.0f);   // (2 + 6) / 2: the NaN is left out, not counted as 0
  EXPECT_TRUE(std::isnan(mean(1, 1)));  // no reading anywhere stays no reading
}

// Only the last `frames` frames count.
TEST(FrameAverager, KeepsOnlyTheLastFrames) {
  FrameAverager avg(3, Seconds(10.0));
  avg.add("cam", constant(100.0f), at(0.0));
  avg.add("cam", constant(1.0f), at(0.1));
  avg.add("cam", constant(2.0f), at(0.2));
  const cv::Mat1f mean = avg.add("cam", constant(3.0f), at(0.3));
  EXPECT_EQ(avg.held("cam"), 3u);
  EXPECT_FLOAT_EQ(mean(0, 0), 2.0f);  // (1 + 2 + 3) / 3, the 100 is gone
}

// The history holds copies: changing a frame after adding it does not change the average.
TEST(FrameAverager, HistoryIsACopy) {
  FrameAverager avg(2, Seconds(2.0));
  cv::Mat1f a = constant(1.0f);
  avg.add("cam", a, at(0.0));
  a.setTo(50.0f);
  const cv::Mat1f mean = avg.add("cam", constant(3.0f), at(0.1));
  EXPECT_FLOAT_EQ(mean(0, 0), 2.0f);
}

// An empty stream id never averages: every frame stands alone and nothing is held.
TEST(FrameAverager, EmptyStreamNeverAverages) {
  FrameAverager avg(3, Seconds(2.0));
  avg.add("", constant(1.0f), at(0.0));
  const cv::Mat1f out = avg.add("", constant(5.0f), at(0.1));
  EXPECT_FLOAT_EQ(out(0, 0), 5.0f);
  EXPECT_EQ(avg.held(""), 0u);
}

// Streams are averaged separately.
TEST(FrameAverager, StreamsAreIndependent) {
  FrameAverager avg(3, Seconds(2.0));
  avg.add("left", constant(1.0f), at(0.0));
  const cv::Mat1f right = avg.add("right", constant(9.0f), at(0.1));
  EXPECT_FLOAT_EQ(right(0, 0), 9.0f);
  const cv::Mat1f left = avg.add("left", constant(3.0f), at(0.2));
  EXPECT_FLOAT_EQ(left(0, 0), 2.0f);
  EXPECT_EQ(avg.held("left"), 2u);
  EXPECT_EQ(avg.held("right"), 1u);
}

// Frames older than max_age (relative to the new frame's time) are not averaged in.
TEST(FrameAverager, DropsFramesOlderThanMaxAge) {
  FrameAverager avg(5, Seconds(2.0));
  avg.add("cam", constant(100.0f), at(0.0));
  avg.add("cam", constant(2.0f), at(1.5));
  const cv::Mat1f mean = avg.add("cam", constant(4.0f), at(2.5));  // 2.5 s after the first: too old
  EXPECT_EQ(avg.held("cam"), 2u);
  EXPECT_FLOAT_EQ(mean(0, 0), 3.0f);

  // Long silence: everything held is stale, the new frame stands alone.
  const cv::Mat1f alone = avg.add("cam", constant(7.0f), at(60.0));
  EXPECT_EQ(avg.held("cam"), 1u);
  EXPECT_FLOAT_EQ(alone(0, 0), 7.0f);
}

// A frame of another size (a reconfigured camera) restarts the history.
TEST(FrameAverager, NewImageSizeRestartsHistory) {
  FrameAverager avg(3, Seconds(2.0));
  avg.add("cam", constant(1.0f), at(0.0));
  avg.add("cam", constant(2.0f), at(0.1));
  EXPECT_EQ(avg.held("cam"), 2u);
  const cv::Mat1f bigger = avg.add("cam", constant(10.0f, 6, 8), at(0.2));
  EXPECT_EQ(avg.held("cam"), 1u);
  ASSERT_EQ(bigger.size(), cv::Size(8, 6));
  EXPECT_FLOAT_EQ(bigger(5, 7), 10.0f);
  const cv::Mat1f mean = avg.add("cam", constant(20.0f, 6, 8), at(0.3));
  EXPECT_EQ(avg.held("cam"), 2u);
  EXPECT_FLOAT_EQ(mean(5, 7), 15.0f);
}

}  // namespace
}  // namespace graspd::perception
