#pragma once
/// @file
/// A TF buffer: the transforms of rt/tf and rt/tf_static, looked up between two frames at a time,
/// as tf2 does it (chains through the tree, interpolation between samples, static = timeless).

#include <deque>
#include <map>
#include <string>

#include <Eigen/Geometry>
#include <tl/expected.hpp>

#include "graspd/common/wire.hpp"

namespace graspd::ros2 {

class TransformBuffer {
 public:
  /// @param cache_s dynamic samples older than this (behind the newest one seen) are forgotten
  explicit TransformBuffer(double cache_s = 10.0) : cache_s_(cache_s) {}

  /// Takes every transform of a TFMessage (rt/tf: dynamic, rt/tf_static: static). A transform
  /// with an empty frame, a frame that is its own parent or a zero quaternion is skipped.
  /// @return how many transforms were taken
  size_t add(const tf2_msgs_msg_dds__TFMessage_& message, bool is_static);

  /// Adds one transform: the pose of `child` in `parent` (maps child coordinates to parent ones).
  void add(const std::string& parent, const std::string& child, double stamp_s, const Eigen::Isometry3d& T_parent_child,
           bool is_static);

  /// T_target_source at `stamp_s`: maps points in `source` into `target`. A dynamic link is
  /// interpolated between the samples around the stamp, or taken from the nearest sample when
  /// that is within `tolerance_s`. A stamp of 0 means the latest (as in tf2).
  tl::expected<Eigen::Isometry3d, std::string> lookup(const std::string& target, const std::string& source,
                                                      double stamp_s, double tolerance_s) const;

  /// Frames the buffer knows (children and parents).
  size_t frame_count() const;

 private:
  struct Sample {
    double stamp_s;
    Eigen::Isometry3d T_parent_child;
  };
  struct Link {
    std::string parent;
    bool is_static = false;
    std::deque<Sample> samples;  // by stamp; one sample when static
  };
  tl::expected<Eigen::Isometry3d, std::string> at(const std::string& child, const Link& link, double stamp_s,
                                                  double tolerance_s) const;

  std::map<std::string, Link> links_;  // by child frame: a TF tree has one parent per frame
  double cache_s_;
};

}  // namespace graspd::ros2
