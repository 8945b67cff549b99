#pragma once
/// @file
/// A scene's grasp labels as the pixels of one rendered image see them (thesis alg. 5.3): the
/// visible contact of every labelled grasp is projected into the image, and each pixel becomes a
/// positive (with the grasp's orientation in the camera frame and its width), a negative, or stays
/// unlabelled (no loss there).

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "graspd/common/geometry.hpp"
#include "graspd/datagen/scene_labels.hpp"
#include "graspd/sim/depth_camera.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::datagen {

enum class PixelLabel : uint8_t { Unlabelled = 0, Negative = 1, Positive = 2 };

struct ImageLabelConfig {
  double max_aliasing = 0.01;  ///< m, a contact farther than this from its pixel's deprojection is not visible
  double min_depth = 0.2;      ///< m, pixels nearer (in the network's input) stay unlabelled
  double max_depth = 1.5;      ///< m, pixels farther stay unlabelled
};

struct ImageLabels {
  cv::Mat1b label;        ///< PixelLabel per pixel
  cv::Mat4f orientation;  ///< at positives: the grasp's quaternion (w, x, y, z), camera frame; 0 elsewhere
  cv::Mat1f width;        ///< m, at positives; 0 elsewhere
  cv::Mat1f quality;      ///< the positive grasp's robust force closure; 0 elsewhere
  /// At positives, the same grasp's turns about its closing axis (PositivePixel in
  /// dataset_format.hpp): turn j is turn0 * Rx(2 pi j / turns), clear where bit j of clear_turns is.
  cv::Mat4f turn0;
  cv::Mat1i clear_turns;
  int turns = 0;          ///< turns about the closing axis that were checked
  int visible = 0;        ///< labelled grasps whose contact passed the visibility test
  int positives = 0;      ///< positive pixels
};

/// Labels one image of `scene`: `rendered` is the clean render (depth and instance mask) from
/// `camera` at T_world_camera, `input_depth` what the network gets (the noisy depth). Object
/// pixels take the label of the grasps whose visible contact lands on them, a positive before a
/// negative and, among positives, the orientation whose approach is nearest the camera's optical
/// axis; table and furniture pixels (id 1) are negatives; pixels whose input depth is invalid or
/// out of range, empty pixels and object pixels no grasp lands on stay unlabelled. A grasp's
/// x axis points from the visible contact to the other, as graspd's grasp frame does.
ImageLabels project_labels(const SceneLabels& labels, const std::vector<sim::SceneObject>& objects,
                           const sim::RayCastScene& rays, const sim::DepthImage& rendered, const cv::Mat1f& input_depth,
                           const PinholeCamera& camera, const Eigen::Isometry3d& T_world_camera, int rotations,
                           const ImageLabelConfig& cfg = {});

/// A picture of an image's labels for a person to look at: the input depth in grey (near is
/// bright, invalid black), negatives tinted red, each positive a dot coloured by its quality
/// (yellow 0.5 to green 1), and for up to `glyphs` positives spread over the image the closing
/// line to the other contact (white) and the approach, 3 cm back from the contact (blue).
cv::Mat3b draw_labels(const cv::Mat1f& input_depth, const ImageLabels& labels, const PinholeCamera& camera,
                      int glyphs = 24);

}  // namespace graspd::datagen
