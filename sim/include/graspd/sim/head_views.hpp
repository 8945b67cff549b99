#pragma once
/// @file
/// How the simulated robot looks before it reaches, the same wherever it runs (graspd-bench
/// in-process, graspd-mockrobot's closed loop, graspd-mockrobot --serve): wherever it comes to
/// stand, its head first turns over the workspace in K views, each sent for graspd to keep in the
/// map of one stream, the map of the old place forgotten first; then the attempt's frame. A view in
/// which the head camera measures nothing is not a frame to send: the head turns, and where no
/// turn helps the robot stands farther back.

#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "graspd/sim/arm_executor.hpp"
#include "graspd/sim/episode.hpp"

namespace graspd::sim {

/// The head camera's stream, on which graspd keeps what the robot saw where it stands.
inline constexpr const char* kHeadStream = "head";

/// Where the head looks before the robot reaches: `views` points 0.25 m around `target`, evenly on
/// the circle in the plane across the base's forward axis (left, then on round over above and
/// below), so that the head turns both ways and up and down within its limits.
std::vector<Eigen::Vector3d> looked_around_targets(const Eigen::Isometry3d& T_world_base, const Eigen::Vector3d& target,
                                                   int views);

/// Whether the camera measured anything: a frame without one reading is not a frame to send.
bool measures_anything(const DepthImage& image);

/// A stance whose head camera measures something, and its frame.
struct MeasuringView {
  RobotStance stance;
  Episode::Frame frame;
  int head_turns = 0;       ///< the head turned away from the view's target this many times
  double stepped_back = 0;  ///< m the robot stood farther back than robot_stance puts it
};

/// Where robot_stance's camera measures nothing (right in front of a shelf, all of it nearer than
/// the camera can measure): the head turned to the points around the target
/// (looked_around_targets, four), then the robot standing farther back, 0.25 m at a time up to
/// 0.75 m, each time with the head turned again. nullopt when no such view measures anything.
std::optional<MeasuringView> view_that_measures(const ArmExecutor& arm, Episode& episode, const Episode::View& view,
                                                double base_radius = 0.27, double clearance = 0.05);

/// Where graspd's map of the head's views goes: the robot's side of it.
struct HeadStream {
  /// Forgets the map of the place the robot stood before.
  std::function<void()> clear;
  /// Sends one view (the robot standing at `stance`) to be kept; false when graspd refused it.
  std::function<bool(const Episode::Frame& view, const RobotStance& stance)> send;
};

/// The robot's head over one run: it remembers where the robot stood, so that it looks around
/// only where it comes to stand anew.
class RobotHead {
 public:
  /// `views`: K (0: one frame per attempt, nothing kept).
  RobotHead(const ArmExecutor& arm, int views, double base_radius = 0.27, double clearance = 0.05);

  /// The frame of the next attempt.
  struct Attempt {
    RobotStance stance;
    Episode::Frame frame;
    int views_sent = 0;  ///< looking around first (0 where the robot stood before)
    int head_turns = 0;  ///< MeasuringView's, where the first view measured nothing (none found: sent as it is)
    double stepped_back = 0;
  };
  /// Where the robot stands for `view`, what it looks at first (into `stream`), and the frame of
  /// the attempt.
  Attempt next(Episode& episode, const Episode::View& view, const HeadStream& stream);

  /// A new scene: the next attempt stands anew, wherever it stands.
  void forget() { stood_.reset(); }

  int views() const { return views_; }

 private:
  int look_around(Episode& episode, const RobotStance& stance, const Eigen::Vector3d& target, const HeadStream& stream);
  const ArmExecutor& arm_;
  int views_;
  double base_radius_, clearance_;
  std::optional<Eigen::Isometry3d> stood_;  ///< the base's pose at the last attempt
};

}  // namespace graspd::sim
