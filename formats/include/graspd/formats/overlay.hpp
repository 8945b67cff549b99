#pragma once
/// @file
/// The overlay graspctl writes beside a result (--overlay FILE): the depth image coloured, the
/// grasps drawn on it and, with a kept map, what the map knew around each grasp.

#include <opencv2/core.hpp>

#include "graspd/formats/frame.hpp"
#include "graspd/formats/result.hpp"

namespace octomap {
class OcTree;
}

namespace graspd::formats {

/// Colourises depth (jet over [min_depth, max_depth], black = no reading) and draws the grasps:
/// the closing line between the contacts, the fingers, the approach, the rank. Best = green.
cv::Mat3b draw_overlay(const cv::Mat& depth, const CameraInfo& camera, const Result& result,
                       double min_depth = 0.2, double max_depth = 1.5);
/// The same, and around each grasp what `map` (the kept map it was planned in, in the base frame)
/// knew of the gripper's space there: the voxels between and around the fingers, the palm and the
/// approach, a dot each, orange where occupied, violet where unknown, none where seen free.
cv::Mat3b draw_overlay(const cv::Mat& depth, const CameraInfo& camera, const Result& result,
                       const octomap::OcTree& map, double min_depth = 0.2, double max_depth = 1.5);
/// The overlay's colours (BGR) of occupied and unknown space around a grasp.
inline const cv::Vec3b kOverlayOccupied(0, 150, 255), kOverlayUnknown(230, 60, 200);

}  // namespace graspd::formats
