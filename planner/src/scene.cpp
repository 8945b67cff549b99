#include "graspd/planner/scene.hpp"

#include <fmt/format.h>
#include <octomap/OcTree.h>

namespace graspd::planner {

Scene::Scene(const PerceptionConfig& perception, const SceneConfig& config, const ArmRobot* robot)
    : keep_(perception.map == "kept"), resolution_(config.resolution), config_(config), robot_(robot) {
  if (robot_ && config_.self_filter) self_filter_.emplace(robot_->geometry, config_.self_filter_padding);
}

SceneUse Scene::update(const std::string& stream_id, octomap::OcTree& frame_map,
                       const Eigen::Isometry3d& T_base_camera, double stamp_s, const Eigen::VectorXd* posture) {
  SceneUse use;
  use.map = &frame_map;
  // The frame's occupied voxels, once: the self filter splits them, the kept map takes the rest.
  std::vector<Eigen::Vector3f> on_robot, surfaces;
  const bool fuses = keep_ && !stream_id.empty();
  if (self_filter_) {
    const auto t0 = std::chrono::steady_clock::now();
    on_robot = self_filter_->cut(frame_map, posture ? *posture : robot_->robot.home, fuses ? &surfaces : nullptr);
    use.self_filtered = true;
    use.self_voxels = on_robot.size();
    use.self_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  if (!fuses) return use;
  auto it = streams_.find(stream_id);
  if (it == streams_.end()) it = streams_.emplace(stream_id, Stream{SceneMap(resolution_, config_)}).first;
  Stream& s = it->second;
  const Eigen::Vector3d camera = T_base_camera.translation();
  if (s.map.frames() > 0) {
    const double jump = (camera - s.camera).norm();
    if (stamp_s < s.stamp_s) {
      use.note = fmt::format(
          "not fused into the map of stream '{}': it is {:.3f} s older than the newest frame "
          "fused (out of order); planned against its own map",
          stream_id, s.stamp_s - stamp_s);
    } else if (jump > config_.max_camera_jump) {
      use.note = fmt::format(
          "not fused into the map of stream '{}': its camera is {:.2f} m from the last frame's, "
          "more than planner.scene.max_camera_jump ({} m); planned against its own map. Clear "
          "the stream's map when the robot's base has moved",
          stream_id, jump, config_.max_camera_jump);
    }
  }
  if (use.note.empty()) {
    if (!self_filter_) surfaces = occupied_centres(frame_map);
    if (frame_map.getResolution() < resolution_) {
      // A frame's map finer than the kept one (planner.scene.resolution) goes in as the kept map's
      // voxels: one ray each, as a frame of that resolution would give them.
      surfaces = voxel_centres(surfaces, resolution_);
      on_robot = voxel_centres(on_robot, resolution_);
    }
    auto fused = s.map.insert(surfaces, camera, on_robot);
    if (fused) {
      s.camera = camera;
      s.stamp_s = stamp_s;
      s.fused_at = std::chrono::steady_clock::now();
      use.fuse_ms = fused->ms;
    } else {
      use.note = fused.error() + "; planned against its own map";
    }
  }
  if (!use.note.empty()) return use;
  use.map = &s.map.tree();
  use.kept = true;
  use.frames = s.map.frames();
  use.voxels = s.map.voxels();
  return use;
}

void Scene::clear(const std::string& stream_id) {
  if (stream_id.empty()) {
    streams_.clear();
  } else {
    streams_.erase(stream_id);
  }
}

StreamMapInfo Scene::info(const std::string& id, const Stream& s) const {
  StreamMapInfo out;
  out.stream_id = id;
  out.frames = s.map.frames();
  out.voxels = s.map.voxels();
  out.age_s = s.map.frames() ? std::chrono::duration<double>(std::chrono::steady_clock::now() - s.fused_at).count() : 0;
  return out;
}

std::vector<StreamMapInfo> Scene::streams() const {
  std::vector<StreamMapInfo> out;
  for (const auto& [id, s] : streams_) out.push_back(info(id, s));
  return out;
}

std::optional<StreamMapInfo> Scene::stream(const std::string& stream_id) const {
  const auto it = streams_.find(stream_id);
  if (it == streams_.end()) return std::nullopt;
  return info(it->first, it->second);
}

const SceneMap* Scene::map(const std::string& stream_id) const {
  const auto it = streams_.find(stream_id);
  return it == streams_.end() ? nullptr : &it->second.map;
}

}  // namespace graspd::planner
