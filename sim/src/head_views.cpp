#include "graspd/sim/head_views.hpp"

#include <cmath>

namespace graspd::sim {

std::vector<Eigen::Vector3d> looked_around_targets(const Eigen::Isometry3d& T_world_base, const Eigen::Vector3d& target,
                                                   int views) {
  constexpr double kRadius = 0.25;
  const Eigen::Vector3d left = T_world_base.linear().col(1), up = Eigen::Vector3d::UnitZ();
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < views; ++i) {
    const double a = 2 * M_PI * i / views;
    out.push_back(target + kRadius * (std::cos(a) * left + std::sin(a) * up));
  }
  return out;
}

bool measures_anything(const DepthImage& image) {
  for (int r = 0; r < image.depth.rows; ++r) {
    const float* row = image.depth.ptr<float>(r);
    for (int c = 0; c < image.depth.cols; ++c) {
      if (std::isfinite(row[c]) && row[c] > 0) return true;
    }
  }
  return false;
}

std::optional<MeasuringView> view_that_measures(const ArmExecutor& arm, Episode& episode, const Episode::View& view,
                                                double base_radius, double clearance) {
  constexpr double kStepBack = 0.25;
  constexpr int kStepsBack = 3;
  constexpr int kHeadTurns = 4;
  for (int back = 0; back <= kStepsBack; ++back) {
    MeasuringView v;
    v.stepped_back = back * kStepBack;
    v.stance = robot_stance(arm, episode, view, base_radius, clearance + v.stepped_back);
    std::vector<Eigen::Isometry3d> cameras{v.stance.T_world_camera};
    for (const Eigen::Vector3d& t : looked_around_targets(v.stance.T_world_base, view.target, kHeadTurns)) {
      cameras.push_back(arm.camera_pose(v.stance.T_world_base, t));
    }
    for (size_t k = 0; k < cameras.size(); ++k) {
      v.frame = episode.render(cameras[k]);
      if (!measures_anything(v.frame.image)) continue;
      v.stance.T_world_camera = cameras[k];
      v.head_turns = static_cast<int>(k);
      return v;
    }
  }
  return std::nullopt;
}

RobotHead::RobotHead(const ArmExecutor& arm, int views, double base_radius, double clearance)
    : arm_(arm), views_(views), base_radius_(base_radius), clearance_(clearance) {}

int RobotHead::look_around(Episode& episode, const RobotStance& stance, const Eigen::Vector3d& target,
                           const HeadStream& stream) {
  stream.clear();
  int sent = 0;
  for (const Eigen::Vector3d& t : looked_around_targets(stance.T_world_base, target, views_)) {
    const Episode::Frame frame = episode.render(arm_.camera_pose(stance.T_world_base, t));
    if (!measures_anything(frame.image)) continue;  // not a frame to send
    sent += stream.send(frame, stance);
  }
  return sent;
}

RobotHead::Attempt RobotHead::next(Episode& episode, const Episode::View& view, const HeadStream& stream) {
  Attempt a;
  a.stance = robot_stance(arm_, episode, view, base_radius_, clearance_);
  const auto stands_anew = [&] { return !stood_ || !a.stance.T_world_base.isApprox(*stood_, 1e-9); };
  if (views_ > 0 && stands_anew()) a.views_sent = look_around(episode, a.stance, view.target, stream);
  stood_ = a.stance.T_world_base;
  a.frame = episode.render(a.stance.T_world_camera);
  if (measures_anything(a.frame.image)) return a;
  // Not a frame to send: the head turns, or the robot stands farther back and looks around there.
  auto better = view_that_measures(arm_, episode, view, base_radius_, clearance_);
  if (!better) return a;  // sent as it is: graspd answers it as an invalid frame
  a.stance = better->stance;
  a.head_turns = better->head_turns;
  a.stepped_back = better->stepped_back;
  if (views_ > 0 && stands_anew()) a.views_sent += look_around(episode, a.stance, view.target, stream);
  stood_ = a.stance.T_world_base;
  a.frame = std::move(better->frame);
  return a;
}

}  // namespace graspd::sim
