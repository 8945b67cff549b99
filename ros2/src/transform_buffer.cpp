#include "graspd/ros2/transform_buffer.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "graspd/ros2/names.hpp"

namespace graspd::ros2 {
namespace {

constexpr int kMaxChain = 100;  // deeper than any robot: a longer chain is a loop

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(a.rotation()).slerp(t, Eigen::Quaterniond(b.rotation())).toRotationMatrix();
  out.translation() = (1 - t) * a.translation() + t * b.translation();
  return out;
}

}  // namespace

size_t TransformBuffer::add(const tf2_msgs_msg_dds__TFMessage_& message, bool is_static) {
  size_t taken = 0;
  for (uint32_t i = 0; i < message.transforms._length; ++i) {
    const auto& ts = message.transforms._buffer[i];
    const std::string parent = wire::to_string(ts.header.frame_id), child = wire::to_string(ts.child_frame_id);
    const auto& q = ts.transform.rotation;
    Eigen::Quaterniond rotation(q.w, q.x, q.y, q.z);
    if (parent.empty() || child.empty() || parent == child || !(rotation.norm() > 1e-9)) continue;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = rotation.normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(ts.transform.translation.x, ts.transform.translation.y, ts.transform.translation.z);
    add(parent, child, seconds(ts.header.stamp.sec, ts.header.stamp.nanosec), T, is_static);
    ++taken;
  }
  return taken;
}

void TransformBuffer::add(const std::string& parent, const std::string& child, double stamp_s,
                          const Eigen::Isometry3d& T_parent_child, bool is_static) {
  Link& link = links_[child];
  if (link.parent != parent || link.is_static != is_static) link.samples.clear();  // re-parented
  link.parent = parent;
  link.is_static = is_static;
  if (is_static) {
    link.samples.assign(1, {stamp_s, T_parent_child});
    return;
  }
  auto pos = std::upper_bound(link.samples.begin(), link.samples.end(), stamp_s,
                              [](double s, const Sample& x) { return s < x.stamp_s; });
  if (pos != link.samples.begin() && std::prev(pos)->stamp_s == stamp_s) {
    std::prev(pos)->T_parent_child = T_parent_child;
  } else {
    link.samples.insert(pos, {stamp_s, T_parent_child});
  }
  const double newest = link.samples.back().stamp_s;
  while (link.samples.size() > 1 && link.samples.front().stamp_s < newest - cache_s_) link.samples.pop_front();
}

tl::expected<Eigen::Isometry3d, std::string> TransformBuffer::at(const std::string& child, const Link& link,
                                                                 double stamp_s, double tolerance_s) const {
  const auto& s = link.samples;
  if (link.is_static || stamp_s == 0) return s.back().T_parent_child;
  const auto after = std::lower_bound(s.begin(), s.end(), stamp_s,
                                      [](const Sample& x, double t) { return x.stamp_s < t; });
  if (after != s.end() && after != s.begin()) {
    const auto before = std::prev(after);
    const double t = (stamp_s - before->stamp_s) / (after->stamp_s - before->stamp_s);
    return interpolate(before->T_parent_child, after->T_parent_child, t);
  }
  const Sample& nearest = after == s.end() ? s.back() : *after;
  if (std::abs(nearest.stamp_s - stamp_s) <= tolerance_s) return nearest.T_parent_child;
  return tl::unexpected(fmt::format("transform {} -> {} is known for t = [{:.3f}, {:.3f}] s, not at {:.3f} s "
                                    "(tolerance {} s)",
                                    link.parent, child, s.front().stamp_s, s.back().stamp_s, stamp_s, tolerance_s));
}

tl::expected<Eigen::Isometry3d, std::string> TransformBuffer::lookup(const std::string& target,
                                                                     const std::string& source, double stamp_s,
                                                                     double tolerance_s) const {
  if (target == source) return Eigen::Isometry3d::Identity();
  // Every ancestor of the source that the links at this stamp reach, with the source's pose in
  // it. A link that fails above the common ancestor does not matter, so its error is kept for later.
  std::map<std::string, Eigen::Isometry3d> up_from_source{{source, Eigen::Isometry3d::Identity()}};
  std::string source_chain = source, source_error;
  {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    std::string frame = source;
    for (int depth = 0; depth < kMaxChain; ++depth) {
      auto it = links_.find(frame);
      if (it == links_.end()) break;
      auto T_parent_frame = at(frame, it->second, stamp_s, tolerance_s);
      if (!T_parent_frame) {
        source_error = T_parent_frame.error();
        break;
      }
      T = *T_parent_frame * T;
      frame = it->second.parent;
      up_from_source[frame] = T;
      source_chain += " -> " + frame;
    }
  }
  Eigen::Isometry3d T_ancestor_target = Eigen::Isometry3d::Identity();
  std::string frame = target, target_chain = target;
  for (int depth = 0; depth <= kMaxChain; ++depth) {
    if (auto hit = up_from_source.find(frame); hit != up_from_source.end()) {
      return T_ancestor_target.inverse() * hit->second;
    }
    auto it = links_.find(frame);
    if (it == links_.end()) break;
    auto T_parent_frame = at(frame, it->second, stamp_s, tolerance_s);
    if (!T_parent_frame) return tl::unexpected(T_parent_frame.error());
    T_ancestor_target = *T_parent_frame * T_ancestor_target;
    frame = it->second.parent;
    target_chain += " -> " + frame;
  }
  if (!source_error.empty()) return tl::unexpected(source_error);
  if (links_.empty()) return tl::unexpected(std::string("no transform received yet on rt/tf or rt/tf_static"));
  return tl::unexpected(fmt::format("no transform from '{}' to '{}': the frames received do not connect them "
                                    "({}; {})",
                                    source, target, source_chain, target_chain));
}

size_t TransformBuffer::frame_count() const {
  std::set<std::string> frames;
  for (const auto& [child, link] : links_) {
    frames.insert(child);
    frames.insert(link.parent);
  }
  return frames.size();
}

}  // namespace graspd::ros2
