#pragma once
/// @file
/// nan-mean averaging of the last N frames of a stream (the thesis averages 10 frames on its
/// real robot, §5.4): a pixel's average uses only the frames that have a reading there.

#include <chrono>
#include <deque>
#include <map>
#include <string>

#include <opencv2/core.hpp>

namespace graspd::perception {

class FrameAverager {
 public:
  /// @param frames how many recent frames of one stream are averaged (1 = off)
  /// @param max_age frames older than this are forgotten
  FrameAverager(int frames, std::chrono::duration<double> max_age) : frames_(frames), max_age_(max_age) {}

  /// Adds a frame of `stream` and returns the nan-mean over its recent frames of the same size.
  /// An empty stream id never averages (every frame stands alone).
  cv::Mat1f add(const std::string& stream, const cv::Mat1f& depth,
                std::chrono::steady_clock::time_point now = std::chrono::steady_clock::now());

  /// Frames currently held for a stream.
  size_t held(const std::string& stream) const;

 private:
  struct Entry {
    std::chrono::steady_clock::time_point time;
    cv::Mat1f depth;
  };
  int frames_;
  std::chrono::duration<double> max_age_;
  std::map<std::string, std::deque<Entry>> streams_;
};

}  // namespace graspd::perception
