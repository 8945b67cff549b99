#pragma once
/// @file
/// The horizontal surfaces a frame saw from above (a table top, a shelf board), and the solid body
/// under each that the frame could not see. A camera sees a board's top face and the edge facing
/// it; under the top, and wherever an object standing on it hides it, the map holds nothing, and
/// in a frame's map space nothing was seen in counts as free. So the gripper checks would let a
/// finger reach under the table behind the object, or the palm rest inside the board above. Here
/// the space under a seen top face, down to a thickness, within the outline of what was seen of
/// it, is solid wherever the frame did not see it free (docs/service.md "Supports").

#include <vector>

#include <Eigen/Geometry>

#include "graspd/planner/config.hpp"

namespace octomap {
class OcTree;
}

namespace graspd {
class SightLines;
}

namespace graspd::planner {

/// One seen top face.
struct SupportPlane {
  double top = 0;                        ///< m, base frame: the height of its face
  std::vector<Eigen::Vector2d> outline;  ///< base x-y: the convex hull of its voxels, counter-clockwise
  Eigen::AlignedBox2d bounds;            ///< of the outline
  size_t voxels = 0;                     ///< the map's voxels it was found in (leaf-sized)
};

class Supports {
 public:
  Supports() = default;
  /// The supports of a base-frame map (z up) seen by the frame `sight`: each run of at most three
  /// voxel layers holding at least config.min_area of horizontal voxels, below the camera; its
  /// top is its voxels' mean height plus half a voxel (a voxel is solid up to its faces). With an
  /// empty `sight` (a frame that sent none) there are none.
  Supports(const octomap::OcTree& map, const SightLines& sight, const SupportConfig& config);

  /// Whether a base-frame point lies in a support's hidden body: under its top by at most the
  /// thickness, inside its outline, and not seen free by the frame.
  bool solid(const Eigen::Vector3d& p) const;
  /// Whether any part of a base-frame box could be in a support's body (else no point of it is).
  bool near(const Eigen::AlignedBox3d& box) const;
  const std::vector<SupportPlane>& planes() const { return planes_; }

 private:
  std::vector<SupportPlane> planes_;
  const SightLines* sight_ = nullptr;
  double thickness_ = 0;
  double lowest_ = 0, highest_ = -1;  ///< the heights a support's body takes: nothing is solid outside them
};

}  // namespace graspd::planner
