#include "graspd/kinematics/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspd::kinematics {

namespace {

/// rad/s or m/s for a joint whose URDF gives no velocity limit.
constexpr double kUnlimitedVelocity = 1.0;

/// Rest-to-rest motion over `length` with a trapezoidal (or, when too short to cruise,
/// triangular) speed profile.
struct Trapezoid {
  double length = 0, speed = 0, acceleration = 0;
  double ramp_time = 0, ramp_length = 0, duration = 0;

  Trapezoid(double l, double v, double a) : length(l), speed(v), acceleration(a) {
    if (length <= 0) return;
    if (speed * speed / acceleration >= length) speed = std::sqrt(acceleration * length);  // no cruise
    ramp_time = speed / acceleration;
    ramp_length = 0.5 * speed * ramp_time;
    duration = 2 * ramp_time + (length - 2 * ramp_length) / speed;
  }
  double at(double t) const {
    if (t <= ramp_time) return 0.5 * acceleration * t * t;
    if (t >= duration - ramp_time) return length - 0.5 * acceleration * (duration - t) * (duration - t);
    return ramp_length + speed * (t - ramp_time);
  }
  double rate(double t) const {
    if (t <= ramp_time) return acceleration * t;
    if (t >= duration - ramp_time) return acceleration * std::max(0.0, duration - t);
    return speed;
  }
  double time_of(double s) const {
    if (s <= ramp_length) return std::sqrt(2 * s / acceleration);
    if (s >= length - ramp_length) return duration - std::sqrt(2 * std::max(0.0, length - s) / acceleration);
    return ramp_time + (s - ramp_length) / speed;
  }
};

/// The fastest a segment `delta` (joint space, per unit of path) may be traversed, and accelerated.
std::pair<double, double> segment_limits(const KinematicChain& chain, const Eigen::VectorXd& a_max,
                                         const Eigen::VectorXd& delta) {
  double v = std::numeric_limits<double>::infinity(), a = v;
  for (Eigen::Index j = 0; j < delta.size(); ++j) {
    const double d = std::abs(delta[j]);
    if (d == 0) continue;
    const double v_max = chain.joints()[static_cast<size_t>(j)].max_velocity;
    v = std::min(v, (v_max > 0 ? v_max : kUnlimitedVelocity) / d);
    a = std::min(a, a_max[j] / d);
  }
  return {v, a};
}

}  // namespace

Eigen::VectorXd JointTrajectory::position_at(double t) const {
  if (points.empty()) return {};
  if (t <= points.front().time) return points.front().position;
  if (t >= points.back().time) return points.back().position;
  const auto next = std::upper_bound(points.begin(), points.end(), t,
                                     [](double time, const TrajectoryPoint& p) { return time < p.time; });
  const auto& b = *next;
  const auto& a = *(next - 1);
  const double f = b.time > a.time ? (t - a.time) / (b.time - a.time) : 1.0;
  return a.position + f * (b.position - a.position);
}

JointTrajectory time_parameterise(const KinematicChain& chain, const Eigen::VectorXd& max_acceleration,
                                  const std::vector<Eigen::VectorXd>& waypoints, Timing timing,
                                  double sample_period) {
  JointTrajectory out;
  out.joint_names = chain.joint_names();
  std::vector<Eigen::VectorXd> path;
  for (const auto& w : waypoints) {
    if (path.empty() || (w - path.back()).cwiseAbs().maxCoeff() > 1e-12) path.push_back(w);
  }
  if (path.empty()) return out;
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(path[0].size());
  out.points.push_back({0, path[0], rest});
  if (path.size() == 1) return out;
  const size_t segments = path.size() - 1;
  const auto samples = [&](double duration) { return std::max(1, static_cast<int>(std::ceil(duration / sample_period))); };

  if (timing == Timing::StopAtWaypoints) {
    double start = 0;
    for (size_t k = 0; k < segments; ++k) {
      const Eigen::VectorXd delta = path[k + 1] - path[k];
      const auto [v, a] = segment_limits(chain, max_acceleration, delta);
      const Trapezoid profile(1, v, a);
      const int n = samples(profile.duration);
      for (int i = 1; i <= n; ++i) {
        const double t = profile.duration * i / n;
        out.points.push_back({start + t, i == n ? path[k + 1] : Eigen::VectorXd(path[k] + profile.at(t) * delta),
                              i == n ? rest : Eigen::VectorXd(profile.rate(t) * delta)});
      }
      start += profile.duration;
    }
    return out;
  }

  // Continuous: the path parameter runs from 0 to `segments`, segment k from k to k + 1.
  double v = std::numeric_limits<double>::infinity(), a = v;
  for (size_t k = 0; k < segments; ++k) {
    const auto [vk, ak] = segment_limits(chain, max_acceleration, path[k + 1] - path[k]);
    v = std::min(v, vk);
    a = std::min(a, ak);
  }
  const Trapezoid profile(static_cast<double>(segments), v, a);
  std::vector<double> times;
  const int n = samples(profile.duration);
  for (int i = 1; i < n; ++i) times.push_back(profile.duration * i / n);
  for (size_t k = 1; k < segments; ++k) times.push_back(profile.time_of(static_cast<double>(k)));
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end(), [](double x, double y) { return y - x < 1e-9; }), times.end());
  for (double t : times) {
    const double s = std::clamp(profile.at(t), 0.0, static_cast<double>(segments));
    const size_t k = std::min(segments - 1, static_cast<size_t>(s));
    const Eigen::VectorXd delta = path[k + 1] - path[k];
    out.points.push_back({t, path[k] + (s - static_cast<double>(k)) * delta, profile.rate(t) * delta});
  }
  out.points.push_back({profile.duration, path.back(), rest});
  return out;
}

}  // namespace graspd::kinematics
