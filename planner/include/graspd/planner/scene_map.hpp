#pragma once
/// @file
/// What graspd knows of the space around the robot, in its base frame: OctoMap's occupied, free
/// and unknown. A frame's points are inserted by ray casting from the camera: every voxel a ray
/// passes becomes free, the voxel it ends in occupied, and what was occupied and is now seen
/// through is free again. Within one frame occupied wins over free (a surface voxel grazed by a
/// neighbouring ray stays a surface).
///
/// The newest frame that sees a voxel decides its state: the sensor model is set so that one hit
/// makes a free voxel occupied and one miss makes an occupied one free (OctoMap's hit and miss
/// probabilities and clamping, below). A robot moves objects between frames, and the map must
/// follow at once; a real sensor's noise is what perception's averaging is for.
///
/// A map is kept per stream (SceneMaps) so that two cameras, or two robots on one service, never
/// clear each other's space; its bounds (a workspace box, a voxel limit, the rays' range) keep it
/// from growing without end on a stream that never clears.

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <tl/expected.hpp>

#include "graspd/planner/config.hpp"

namespace octomap {
class OcTree;
}  // namespace octomap

namespace graspd::planner {
namespace internal {
class KeyGrid;
}

/// What the map says of a point.
enum class Knowledge { Unknown, Free, Occupied };

/// A readable name ("unknown", "free", "occupied").
const char* to_string(Knowledge k);

/// What one frame changed.
struct FrameFusion {
  size_t occupied = 0;  ///< voxels the frame's points ended in
  size_t free = 0;      ///< voxels its rays passed through
  double ms = 0;        ///< ray casting and the update
};

class SceneMap {
 public:
  /// @param resolution voxel edge, m (planner.scene.resolution)
  SceneMap(double resolution, const SceneConfig& config);
  ~SceneMap();
  SceneMap(SceneMap&&) noexcept;
  SceneMap& operator=(SceneMap&&) noexcept;

  /// Inserts one frame: `points` (voxel centres, as occupied_centres gives them) in the base frame, seen from `origin`
  /// (the camera's optical centre, base frame). A reading farther than planner.scene.max_range is not used (neither its
  /// end nor its ray), and only the part of a ray inside the workspace box is. A frame that could
  /// grow the map past planner.scene.max_voxels is not inserted: the error says so and what to do,
  /// and the map stays as it was.
  ///
  /// `robot_points`: readings of the robot itself (SelfFilter::cut). Their rays are seen through as
  /// any others, and their own voxels are free: the robot stands there, so nothing else can.
  tl::expected<FrameFusion, std::string> insert(const std::vector<Eigen::Vector3f>& points,
                                                const Eigen::Vector3d& origin,
                                                const std::vector<Eigen::Vector3f>& robot_points = {});

  /// Forgets everything: all space is unknown again.
  void clear();

  /// What the map says at `p` (base frame); outside the workspace box: unknown.
  Knowledge at(const Eigen::Vector3d& p) const;

  /// The unknown voxels in the box [lo, hi] of the base frame that face a free one, as centres: the
  /// border of the space seen free. Whatever moves from seen-free space into space never seen
  /// crosses it, so a motion checked against these voxels stays in seen space. Beyond the
  /// workspace box everything is unknown: a free voxel on its faces borders it.
  std::vector<Eigen::Vector3d> unseen_border(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;

  /// The OctoMap itself, for the collision checks (occupied leaves: isNodeOccupied).
  const octomap::OcTree& tree() const { return *tree_; }

  /// Leaves held (free and occupied, after pruning).
  size_t voxels() const;
  /// Frames inserted since the map was made or cleared.
  size_t frames() const { return frames_; }

  /// Writes the map in OctoMap's binary format (.bt, as Debian's octovis opens it).
  tl::expected<void, std::string> write(const std::string& path) const;
  /// The same, as bytes.
  std::vector<uint8_t> bytes() const;

 private:
  SceneConfig config_;
  std::unique_ptr<octomap::OcTree> tree_;
  size_t frames_ = 0;
  // A frame's work space, kept between frames so that no frame allocates it anew.
  std::unique_ptr<internal::KeyGrid> occupied_, free_;
  /// The voxels of the workspace box at the free clamp (insert(): they need no update).
  std::unique_ptr<internal::KeyGrid> settled_free_;
  bool has_settled_ = false;
};

/// The centres of a map's occupied leaves (a leaf pruned to more than one voxel gives the centre
/// of each voxel it covers): the endpoints of the rays of a frame whose occupied-only map
/// perception built.
std::vector<Eigen::Vector3f> occupied_centres(const octomap::OcTree& map);
/// The centres of the voxels of `resolution` (on OctoMap's grid) that hold any of `points`, each
/// once, in the order of the points first in them: a finer map's voxel centres as a coarser map's.
std::vector<Eigen::Vector3f> voxel_centres(const std::vector<Eigen::Vector3f>& points, double resolution);
/// An occupied-only map of `map`'s occupied voxels at a coarser `resolution`: a coarse voxel is
/// occupied where any fine one in it is.
std::unique_ptr<octomap::OcTree> coarser_map(const octomap::OcTree& map, double resolution);

}  // namespace graspd::planner
