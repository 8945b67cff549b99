#pragma once
/// @file
/// The scene graspd plans in, one per planner (the service): for each frame, the map its grasps
/// and arm motions are checked against. With perception.map "frame" that is the frame's own map
/// (what perception built: occupied voxels only, as the thesis's one-view protocols assume). With
/// "kept", a frame of a stream (a non-empty stream_id) is first ray-cast into its stream's
/// SceneMap, and planned against everything that stream has seen since it was cleared.
///
/// The map lives in the robot's base frame: the base is taken to stand still between clears. A
/// frame is not fused where it cannot belong to its stream's map, and is planned against its own
/// map instead: when it is older than the newest frame fused (out of order), or when its camera is
/// farther than planner.scene.max_camera_jump from the last one fused (the base moved, or its pose
/// is wrong). Clear the stream's map after the base moves.
///
/// With a robot (planner.arm.enabled) and planner.scene.self_filter, the robot's own links are cut
/// out of every frame's map first, in both modes (SelfFilter): the arm in view is not an obstacle,
/// and in a kept map the space it stands in is seen.

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspd/perception/config.hpp"
#include "graspd/planner/arm_robot.hpp"
#include "graspd/planner/config.hpp"
#include "graspd/planner/scene_map.hpp"
#include "graspd/planner/self_filter.hpp"

namespace octomap {
class OcTree;
}

namespace graspd::planner {

/// One stream's map, as the status tells it.
struct StreamMapInfo {
  std::string stream_id;
  size_t frames = 0;  ///< fused since it was started or cleared
  size_t voxels = 0;  ///< leaves, free and occupied
  double age_s = 0;   ///< since the newest frame fused
};

/// What a frame was planned against.
struct SceneUse {
  const octomap::OcTree* map = nullptr;  ///< plan against this (the frame's own, or its stream's)
  bool kept = false;                     ///< the stream's map
  std::string note;    ///< why the frame was not fused into its stream's map ("" when it was, or in frame mode)
  size_t frames = 0;   ///< kept: frames in the stream's map
  size_t voxels = 0;   ///< kept: its leaves
  double fuse_ms = 0;  ///< kept: the frame's ray casting and update
  bool self_filtered = false;  ///< the robot's links were cut out of the frame's map
  size_t self_voxels = 0;      ///< the frame's voxels on the robot, cut out
  double self_ms = 0;          ///< the cut
};

class Scene {
 public:
  /// `robot`: the robot whose links are cut out of the frames (null: none); it must outlive the scene.
  Scene(const PerceptionConfig& perception, const SceneConfig& config, const ArmRobot* robot = nullptr);

  /// The map to plan a frame against. `frame_map`: the frame's occupied voxels (base frame), which
  /// must outlive the use, and from which the robot is cut; `stamp_s`: the frame's acquisition time;
  /// `posture`: the planning group's joints when the frame was taken (null: the home posture).
  SceneUse update(const std::string& stream_id, octomap::OcTree& frame_map, const Eigen::Isometry3d& T_base_camera,
                  double stamp_s, const Eigen::VectorXd* posture = nullptr);

  /// Forgets a stream's map ("" : every stream's). The next frame starts it afresh.
  void clear(const std::string& stream_id);

  /// A stream's map, null when it has none.
  const SceneMap* map(const std::string& stream_id) const;

  /// Whether frames of streams are kept (perception.map: kept).
  bool keeps() const { return keep_; }

  /// Every stream's map, by stream id.
  std::vector<StreamMapInfo> streams() const;
  /// One stream's; nullopt when it has none.
  std::optional<StreamMapInfo> stream(const std::string& stream_id) const;

 private:
  struct Stream {
    SceneMap map;
    Eigen::Vector3d camera = Eigen::Vector3d::Zero();  ///< of the newest frame fused
    double stamp_s = 0;                                ///< of the newest frame fused
    std::chrono::steady_clock::time_point fused_at{};  ///< when it was fused
  };
  StreamMapInfo info(const std::string& id, const Stream& s) const;
  bool keep_;
  double resolution_;
  SceneConfig config_;
  const ArmRobot* robot_;
  std::optional<SelfFilter> self_filter_;
  std::map<std::string, Stream> streams_;
};

}  // namespace graspd::planner
