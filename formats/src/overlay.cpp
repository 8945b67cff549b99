#include "graspd/formats/overlay.hpp"

#include <cmath>

#include <octomap/OcTree.h>
#include <opencv2/imgproc.hpp>

#include "graspd/formats/files.hpp"

namespace graspd::formats {

namespace {

/// What `map` knew of the gripper's space around each grasp, drawn as a dot per voxel: occupied and
/// unknown; seen free is left undrawn.
void draw_known_space(cv::Mat3b& out, const PinholeCamera& cam, const Result& result, const octomap::OcTree& map) {
  const double res = map.getResolution();
  for (const auto& g : result.grasps) {
    // The grasp frame: x closing, z the approach (towards the object); the fingers reach 2 cm back
    // from the grasp point, the palm and the approach behind them.
    const double half = 0.5 * g.width + res;
    for (double z = -0.06; z <= 0.01 + 1e-9; z += res) {
      for (double x = -half; x <= half + 1e-9; x += res) {
        for (double y = -res; y <= res + 1e-9; y += res) {
          const Eigen::Vector3d local(x, y, z);
          const Eigen::Vector3d p = g.T_base_grasp * local;
          const octomap::OcTreeNode* node = map.search(p.x(), p.y(), p.z());
          if (node && !map.isNodeOccupied(node)) continue;
          const Eigen::Vector3d c = g.T_camera_grasp * local;
          if (c.z() <= 0) continue;
          const Eigen::Vector2d uv = cam.project(c);
          const cv::Point at(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
          const cv::Vec3b colour = node ? kOverlayOccupied : kOverlayUnknown;
          cv::circle(out, at, 1, cv::Scalar(colour[0], colour[1], colour[2]), cv::FILLED);
        }
      }
    }
  }
}

cv::Mat3b overlay(const cv::Mat& depth, const CameraInfo& camera, const Result& result, const octomap::OcTree* map,
                  double min_depth, double max_depth) {
  const cv::Mat1f z = depth_in_metres(depth, camera.depth_unit);
  cv::Mat1b scaled(z.size());
  cv::Mat1b missing(z.size());
  for (int r = 0; r < z.rows; ++r)
    for (int c = 0; c < z.cols; ++c) {
      const float d = z(r, c);
      const bool reading = d >= min_depth && d <= max_depth;  // false for NaN too
      missing(r, c) = reading ? 0 : 255;
      scaled(r, c) = reading ? static_cast<uint8_t>((d - min_depth) / (max_depth - min_depth) * 255.0) : 0;
    }
  cv::Mat3b out;
  cv::applyColorMap(scaled, out, cv::COLORMAP_JET);
  out.setTo(cv::Vec3b(0, 0, 0), missing);
  // Dim the background so the grasps stand out.
  out = out * 0.6;

  const PinholeCamera cam = PinholeCamera::from_k(camera.width, camera.height, camera.k.data());
  if (map) draw_known_space(out, cam, result, *map);
  const auto px = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d uv = cam.project(p);
    return cv::Point(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
  };
  const int n = static_cast<int>(result.grasps.size());
  for (int i = n - 1; i >= 0; --i) {  // best drawn last, on top
    const auto& g = result.grasps[i];
    const Eigen::Isometry3d& T = g.T_camera_grasp;
    const Eigen::Vector3d x = T.linear().col(0), y = T.linear().col(1), zax = T.linear().col(2);
    const Eigen::Vector3d tcp = T.translation();
    const double half = 0.5 * g.width;
    const double finger = 0.02;
    const ArmPlanInfo* plan = arm_plan_of(result, static_cast<uint32_t>(i));
    const bool unreachable = plan && !plan->reachable();
    // Unreachable for the arm: red, and crossed out below.
    const cv::Scalar colour = unreachable ? cv::Scalar(60, 60, 255)
                              : i == 0    ? cv::Scalar(60, 255, 60)
                                          : cv::Scalar(255, 255, 255);
    const int thick = i == 0 ? 2 : 1;
    const Eigen::Vector3d a = tcp - half * x, b = tcp + half * x;
    cv::line(out, px(a), px(b), colour, thick, cv::LINE_AA);  // closing line
    for (const auto& f : {a, b}) {
      cv::line(out, px(f - finger * zax), px(f), colour, thick, cv::LINE_AA);  // fingers
      cv::line(out, px(f - 0.005 * y), px(f + 0.005 * y), colour, thick, cv::LINE_AA);
    }
    cv::line(out, px(a - finger * zax), px(b - finger * zax), colour, thick, cv::LINE_AA);  // palm
    cv::line(out, px(tcp - finger * zax), px(tcp - 2.5 * finger * zax), colour, thick, cv::LINE_AA);  // approach
    cv::circle(out, cv::Point(g.u, g.v), 3, cv::Scalar(0, 0, 255), cv::FILLED, cv::LINE_AA);  // visible contact
    // Its number; with the arm, where the arm takes it otherwise than the proposer drew it, the
    // turn kept about the closing axis in degrees and "f" when flipped: "2 +30f".
    std::string label = std::to_string(i + 1);
    if (static_cast<size_t>(i) < result.choices.size()) {
      const GraspChoice& c = result.choices[static_cast<size_t>(i)];
      if (c.turn != 0 || c.flipped) {
        char turn[48];
        std::snprintf(turn, sizeof turn, " %+.0f%s", c.turn * 180 / M_PI, c.flipped ? "f" : "");
        label += turn;
      }
    }
    cv::putText(out, label, px(tcp - 2.5 * finger * zax) + cv::Point(3, -3), cv::FONT_HERSHEY_SIMPLEX, 0.4, colour, 1,
                cv::LINE_AA);
    if (unreachable) {
      const cv::Point c = px(tcp);
      cv::line(out, c + cv::Point(-6, -6), c + cv::Point(6, 6), colour, 2, cv::LINE_AA);
      cv::line(out, c + cv::Point(-6, 6), c + cv::Point(6, -6), colour, 2, cv::LINE_AA);
    }
  }
  std::string caption = result.ok ? std::to_string(n) + " grasps (best: green)" : "error: " + result.message;
  std::string legend;
  if (result.ok && result.arm) {
    int reachable = 0;
    for (const auto& p : result.arm->plans) reachable += p.reachable();
    caption += "; arm reaches " + std::to_string(reachable) + " of " + std::to_string(result.arm->plans.size()) +
               " planned (not: red x)";
    legend = "+30f: the arm takes it turned 30 deg about its closing axis, f: flipped";
  }
  cv::putText(out, caption, cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  std::vector<std::string> lines{legend};
  if (map) lines.push_back("around the grasps, in the kept map: orange occupied, violet unknown");
  int y = 36;
  for (const auto& line : lines) {
    if (line.empty()) continue;
    cv::putText(out, line, cv::Point(8, y), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    y += 16;
  }
  return out;
}

}  // namespace

cv::Mat3b draw_overlay(const cv::Mat& depth, const CameraInfo& camera, const Result& result, double min_depth,
                       double max_depth) {
  return overlay(depth, camera, result, nullptr, min_depth, max_depth);
}

cv::Mat3b draw_overlay(const cv::Mat& depth, const CameraInfo& camera, const Result& result,
                       const octomap::OcTree& map, double min_depth, double max_depth) {
  return overlay(depth, camera, result, &map, min_depth, max_depth);
}

}  // namespace graspd::formats
