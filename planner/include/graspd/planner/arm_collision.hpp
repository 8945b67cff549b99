#pragma once
/// @file
/// The robot arm's collision world: the robot's links (their URDF shapes, grown by a margin)
/// against the occupied voxels of the frame's OctoMap within the arm's reach, against the border of
/// the space never seen where the map is a stream's kept one, and against each other through the
/// allowed-collision matrix.
///
/// Every check first bounds each link's clearance with spheres that hold its shapes
/// (kinematics::covering_spheres) and the nearest occupied voxel (a k-d tree of the voxel centres);
/// only a link whose spheres touch a voxel is tested exactly, its FCL shapes against the boxes of the
/// voxels near it. The voxels are boxes here rather than FCL's octree: an octree is built once for
/// one set of obstacles, and the object between the fingers is an obstacle on the way to the
/// pre-grasp pose but not on the approach (FCL 0.7's octree distances are wrong too: docs/architecture.md).
/// The clearances also size the steps of a motion check: a link with clearance c cannot touch
/// anything while no point of it moves farther than c.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspd/kinematics/robot_geometry.hpp"

namespace octomap {
class OcTree;
}

namespace graspd::planner {

class SceneMap;

class ArmCollisionWorld {
 public:
  /// A box in the base frame whose voxels are not obstacles (at the grasp: the object).
  struct Box {
    Eigen::Isometry3d T_base_box = Eigen::Isometry3d::Identity();
    Eigen::Vector3d size = Eigen::Vector3d::Zero();
    bool contains(const Eigen::Vector3d& p_base) const;
  };

  /// `map` is the frame's OctoMap in the planning group's base frame (graspd's base frame); occupied
  /// voxels farther than the arm's reach from the chain's root are left out. `motion_resolution`
  /// (m): on a motion, no point of the robot moves farther than this between two checks where the
  /// clearance does not allow a longer step; keep it below the voxel size (docs/architecture.md: coarser steps
  /// pass through thin obstacles). The geometry and the matrix must outlive the world; the world is
  /// read-only after construction and may be queried from several threads.
  ArmCollisionWorld(const kinematics::RobotGeometry& robot, const kinematics::AllowedCollisions& allowed,
                    const octomap::OcTree& map, double margin, double motion_resolution = 0.004);

  /// Space never seen, as an obstacle: the voxels of `kept` that border it within the arm's reach
  /// (SceneMap::unseen_border) are obstacles to the arm's links like occupied ones, so that the
  /// arm moves only through space seen free. The arm's links are those a revolute joint moves; the
  /// robot's body, which the torso lift at most moves, rises and sinks in its own column, which its
  /// camera cannot see. Border voxels within `self_padding` of the robot's links at `posture` (its
  /// start), or within `shoulder_space` of the shoulder there (the origin of the first link a
  /// revolute joint moves), are no obstacles: the robot stands in space its own camera does not
  /// see, and the space right in front of its chest lies under the camera.
  struct Unseen {
    const SceneMap* kept = nullptr;
    Eigen::VectorXd posture;
    double self_padding = 0.05;
    double shoulder_space = 0.3;
  };
  ArmCollisionWorld(const kinematics::RobotGeometry& robot, const kinematics::AllowedCollisions& allowed,
                    const octomap::OcTree& map, double margin, double motion_resolution, const Unseen& unseen);
  ~ArmCollisionWorld();
  ArmCollisionWorld(ArmCollisionWorld&&) noexcept;
  ArmCollisionWorld& operator=(ArmCollisionWorld&&) noexcept;

  /// What a check leaves out: voxels whose centres lie in an `ignore` box are not obstacles; with
  /// `tool_checked`, the tool's links (kinematics::RobotGeometry::on_tool: the gripper) are not
  /// checked against the map, because the gripper check (grasp_checker.hpp) has checked them there,
  /// with its own model and around the object, on the approach and the lift. Self-collision is
  /// always checked.
  struct Skip {
    std::vector<Box> ignore;
    bool tool_checked = false;
  };

  /// What touches at q (the planning group's joints): two links (names in alphabetical order), a
  /// link and "the map" (occupied space), or a link and "unseen space"; nullopt when nothing does.
  struct Contact {
    std::string link, other;
  };
  std::optional<Contact> collision(const Eigen::VectorXd& q, const Skip& skip) const;
  std::optional<Contact> collision(const Eigen::VectorXd& q) const { return collision(q, Skip()); }

  /// The first contact on the straight joint-space motion from a to b (both ends included), and
  /// where on it (0 at a, 1 at b); nullopt when the motion is free. `checks`, when given, counts the
  /// configurations checked.
  struct MotionContact {
    Contact contact;
    double at = 0;
  };
  std::optional<MotionContact> motion_collision(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Skip& skip,
                                                int* checks = nullptr) const;
  std::optional<MotionContact> motion_collision(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    return motion_collision(a, b, Skip());
  }

  /// Occupied voxels kept (within reach).
  size_t voxels() const;
  /// Voxels of the border of unseen space kept (within reach, away from the robot's own links).
  size_t unseen_voxels() const;
  double margin() const;
  double voxel_size() const;  ///< m, the map's resolution
  double motion_resolution() const;
  const kinematics::KinematicChain& chain() const;
  const kinematics::RobotGeometry& robot() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::planner
