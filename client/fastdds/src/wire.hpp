#pragma once
/// @file
/// Small pieces both subcommands put on or read off the wire: the time stamp, and the JSON of the
/// generated Point and Quaternion types (graspd's and ROS 2's have the same accessors).

#include <chrono>
#include <cstdint>

#include <nlohmann/json.hpp>

namespace graspd::fastdds {

/// builtin_interfaces/Time (graspd's Time has the same two fields).
struct Stamp {
  int32_t sec = 0;
  uint32_t nanosec = 0;
};

/// The wall-clock time now.
inline Stamp now_stamp() {
  const auto ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  return {static_cast<int32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000)};
}

/// [x, y, z] of a generated Point.
template <class Point>
nlohmann::json point_json(const Point& p) {
  return {p.x(), p.y(), p.z()};
}

/// [w, x, y, z] of a generated Quaternion (graspctl's JSON order).
template <class Quaternion>
nlohmann::json quaternion_wxyz_json(const Quaternion& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}

}  // namespace graspd::fastdds
