#pragma once
/// @file
/// A proposed grasp refined against the depth it came from, with no network: the closing axis
/// aligned with the surface normal at the visible contact, the width taken from where the depth
/// shows the object ends along that axis, the approach the nearest to the proposer's that is square
/// to the new axis. A grasp the refinement would turn too far is dropped: the network and the
/// surface disagree about what it is.

#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "graspd/common/geometry.hpp"
#include "graspd/common/grasp.hpp"
#include "graspd/inference/config.hpp"

namespace graspd::inference {

/// The surface at a contact, fitted to the depth around its pixel.
struct SurfacePatch {
  Eigen::Vector3d normal;  ///< unit, facing the camera
  int points = 0;          ///< the readings it was fitted to
  double rms = 0;          ///< m, their distance from the fitted plane
};

/// The plane through the readings within `radius` (m) of `contact`, a visible point of pixel
/// (u, v), fitted twice: to all of them, then to those within `tolerance` (m) of the first plane, so
/// that another surface at a crease or a silhouette does not tilt it. None where fewer than
/// `min_points` readings remain.
std::optional<SurfacePatch> fit_surface(const cv::Mat1f& depth, const PinholeCamera& camera, int u, int v,
                                        const Eigen::Vector3d& contact, double radius, double tolerance,
                                        int min_points);

/// How far along `axis` from `contact` (camera frame) the depth shows space in front of the
/// observed surface, seen free: the far side of the object closed on, an upper bound of its
/// width. None where every point up to `max_width` lies behind the surface (hidden from the
/// camera: the far side is not seen) or outside the image.
std::optional<double> seen_far_side(const cv::Mat1f& depth, const PinholeCamera& camera,
                                    const Eigen::Vector3d& contact, const Eigen::Vector3d& axis, double max_width,
                                    double step, double tolerance);

/// What refining a grasp did.
struct Refined {
  GraspProposal grasp;
  double turn_rad = 0;  ///< between the proposer's closing axis and the refined one
};

/// `grasp` refined against `depth` (the frame it was proposed on, metres, NaN = no reading), or
/// none when it is dropped: no surface to fit near its contact, a turn beyond
/// refine.max_turn_deg, or the depth shows free space right behind the contact along the new axis
/// (the axis points out of the object). The contact may move to a point within
/// refine.search_radius_px of the proposer's (the network's head is coarser than the image): the
/// one whose surface is the nearest square to the proposer's closing axis.
std::optional<Refined> refine_grasp(const GraspProposal& grasp, const cv::Mat1f& depth, const PinholeCamera& camera,
                                    const RefineConfig& refine, double max_opening);

}  // namespace graspd::inference
