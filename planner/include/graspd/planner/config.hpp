#pragma once
/// @file
/// The planner worker's configuration: the `planner:` section of graspd's YAML (the gripper's
/// checks, the arm's planning, the map kept over a stream's frames).

#include <string>
#include <vector>

namespace graspd {

class ConfigSection;
class ConfigSummary;

/// The arm's motion planning: which robot, how many grasps a frame, how long.
struct ArmPlanningConfig {
  bool enabled = false;         ///< plan the arm's motion for the best grasps (off: the free gripper only)
  std::string robot;            ///< robot description YAML; empty: the shipped models/robots/tiago_like.yaml
  int top_k = 5;                ///< collision-free grasps planned per frame, best first
  double time_budget_s = 0.5;   ///< for all of a frame's plans together
  double grasp_time_budget_s = 0.25;  ///< at most for one grasp
  int threads = 2;              ///< grasps planned at once
  std::string planner = "RRTConnect";  ///< OMPL planner: RRTConnect, RRT, BiTRRT, KPIECE1, LBKPIECE1, PRM
  double motion_resolution = 0.004;    ///< m a robot point moves between motion checks near obstacles
  double cartesian_step = 0.005;       ///< m between IK waypoints of the approach and the lift
  /// The orientations of a contact the arm is planned for (planner/planner_stage.hpp): the
  /// proposer's, then turned about the closing axis in steps of turn_step_deg up to max_turn_deg
  /// either way (0: the proposer's only), each also flipped 180 deg about the approach with `flip`.
  double turn_step_deg = 15;
  double max_turn_deg = 90;
  bool flip = true;
  /// IK solutions at the grasp tried for an orientation other than the proposer's (the
  /// proposer's gets ArmPlannerOptions' six): fewer, so that many turns fit the budget.
  int turn_ik_attempts = 2;
  /// s of wall time for one IK solve at the grasp, its restarts included (TRAC-IK's 5 ms); a
  /// slower or busier machine may want more
  double ik_time_budget_s = 0.005;
  /// Attempts of one IK solve at the grasp at most, its seed's and its restarts (0: as many as
  /// ik_time_budget_s allows). A count makes the solve the same on a busy machine as on an idle
  /// one; the time budget still bounds it.
  int ik_max_attempts = 0;
  /// "obstacle": planned in a stream's kept map (perception.map kept), the arm moves only through
  /// space seen free: the border of the space never seen is an obstacle to it (docs/service.md
  /// "Unseen space and the arm"); "free": unseen space is free for the arm, as in a frame's own map.
  std::string unseen_space = "free";
  /// m: unseen space within this of the robot's links at the start posture is not an obstacle (the
  /// head camera does not see the robot itself, and the robot is where it stands).
  double self_padding = 0.05;
  /// m: nor within this of the arm's shoulder (the first link a revolute joint moves) at the start:
  /// the space right in front of the robot's chest, where the upper arm swings, lies under the
  /// head camera, which cannot look into it.
  double shoulder_space = 0.3;
  /// s: a joint state (graspd/v1/joint_state) older than this when a frame is planned is not used:
  /// the arm is planned from the home posture.
  double joint_state_max_age_s = 1.0;

  void read(ConfigSection& section);
  std::vector<std::string> validate() const;
  /// The OMPL planners graspd can run, by name.
  static const std::vector<std::string>& planners();
  /// The same as a list for messages: "RRTConnect, RRT, ...".
  static std::string planner_list();
};

/// The hidden body of the horizontal surfaces a frame saw from above (planner/supports.hpp).
struct SupportConfig {
  /// m under a seen top face that is solid where the frame did not see it free (0: no supports).
  double thickness = 0.02;
  /// m^2 of horizontal voxels a layer of the map needs to be a support (an object's top is smaller).
  double min_area = 0.02;
};

/// The map kept over a stream's frames (planner/scene_map.hpp), in the robot's base frame.
struct SceneConfig {
  std::vector<double> workspace_min{-3.0, -3.0, -0.5};  ///< m: the map holds this box of the base frame
  std::vector<double> workspace_max{3.0, 3.0, 2.5};     ///< m
  /// m: the kept map's voxels. Coarser than a frame's own map (perception.octomap_resolution): the
  /// kept map also holds the free space of every ray, and that grows with the cube of the detail.
  /// The arm's links are checked against a finer frame map at this resolution too.
  double resolution = 0.01;
  /// Leaves one map may hold (free and occupied; at 1 cm about 2 m³ of seen space). A frame that
  /// could pass it is not inserted, and the log says so.
  int max_voxels = 2000000;
  double max_range = 3.0;  ///< m: readings farther are not used (a depth camera's far readings are its worst)
  /// m: a frame whose camera is farther than this from the last frame fused into its stream's map
  /// is not fused (the base moved, or the pose is wrong): planner/scene.hpp.
  double max_camera_jump = 0.5;
  /// With planner.arm.enabled, the robot's own links (its description at the posture planned from,
  /// grown by self_filter_padding, m) are cut out of every frame's map before it is planned in or
  /// fused: the arm in view is no obstacle to itself (planner/self_filter.hpp).
  bool self_filter = true;
  double self_filter_padding = 0.03;

  void read(ConfigSection& section);
  std::vector<std::string> validate() const;
};

struct PlannerConfig {
  double collision_margin = 0.002;      ///< m, added around the gripper model (2 mm: a 5 mm margin rejected most grasps on lying objects)
  /// m: an occupied voxel this near the region between the fingers (or within half its diagonal,
  /// where that is more) is taken for the object they hold: the object's noisy surface in front of
  /// its visible contact is no obstacle to closing. An obstacle this near the object cannot be
  /// told apart from it. Not beyond the far pad: there only half the voxel's diagonal, for what
  /// lies farther is under the far finger.
  double object_tolerance = 0.009;
  double sweep_step = 0.01;             ///< m between poses checked along approach and lift
  double max_upward_approach_deg = 10;  ///< approach may point at most this far above horizontal
  bool publish_colliding = false;       ///< also return grasps that collide (flagged)
  /// "free": unseen space counts as free, as in the thesis's one-view protocols; "contact": the
  /// visible contact must have been seen; "avoid": the gripper must approach through space a frame
  /// saw; "prefer": as "avoid", and a grasp clear only with unseen space free (its own orientation,
  /// or backed off) comes after all those that are (docs/service.md "Unseen space").
  std::string unseen_space = "prefer";
  /// m: a candidate that collides (at the grasp, on its approach, closing or lifting) is checked
  /// once more this far back along its approach, and taken there where that is clear (0: not).
  /// Within gripper.fingertip_offset the fingertips still reach past the contact, so the fingers
  /// close on the same contact, a little nearer their tips; it frees grasps whose fingertips the
  /// map puts in the table.
  double back_off = 0.005;
  /// The free gripper's turns (planner/planner_stage.hpp): a candidate that fails the check where
  /// proposed (and backed off) is checked turned about its closing axis in steps of turn_step_deg
  /// up to max_turn_deg either way, nearest first, and taken at the first turn that is clear (0:
  /// not turned). With the arm, its own turns (planner.arm) do this instead.
  double turn_step_deg = 15;
  double max_turn_deg = 90;
  /// Turns are tried only until this many candidates are clear (through seen space, with
  /// unseen_space "prefer"): the best grasps published are then those a turn of every candidate
  /// would give, and the rest are the candidates clear as proposed.
  int turn_until_clear = 3;
  /// How a turned grasp treats unseen space, as unseen_space does the proposer's own: the network
  /// drew its orientation from what the camera saw, a turn sweeps the gripper elsewhere.
  std::string turn_unseen_space = "avoid";
  SupportConfig support;
  ArmPlanningConfig arm;
  SceneConfig scene;

  /// Reads its section of the YAML over the defaults (load_config; unknown keys are errors).
  void read(ConfigSection& section);
  /// Its part of the start-up log line (Config::summary); the scene's limits where `kept_map`.
  void summarize(ConfigSummary& summary, bool kept_map) const;
  std::vector<std::string> validate() const;
  /// Whether the gripper check reads where a frame saw (perception then sends its sight lines):
  /// for unseen space, and for what of a support the frame did not see.
  bool reads_unseen_space() const {
    return unseen_space != "free" || (turn_step_deg > 0 && !arm.enabled && turn_unseen_space != "free") ||
           support.thickness > 0;
  }
};

}  // namespace graspd
