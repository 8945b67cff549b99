#pragma once
/// @file
/// graspd's configuration: one YAML file, one section per component, every value defaulted to
/// the thesis value (Konrad 2023) or a measured one, and validated before anything starts.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspd {

/// A configuration file could not be read or holds invalid values (start-up error).
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parallel-jaw gripper geometry (PAL-like default; docs/architecture.md "The gripper model"). Grasp frame: x closing,
/// z approach, origin at the TCP between the finger pads.
struct GripperConfig {
  double max_opening = 0.08;       ///< m, PAL gripper stroke
  /// m, the opening it approaches, closes from and retreats with; 0 = fully open (max_opening),
  /// as in the thesis. Smaller fits between clutter, but a grasp wider than it cannot be taken.
  double pregrasp_opening = 0;
  double finger_length = 0.05;     ///< m along z
  double finger_thickness = 0.01;  ///< m along x
  double finger_width = 0.02;      ///< m along y
  double fingertip_offset = 0.01;  ///< m the fingertips reach past the TCP along +z
  double palm_depth = 0.03;        ///< m along z, behind the finger roots
  double palm_width = 0.05;        ///< m along y
  double pregrasp_offset = 0.10;   ///< m back along -z (thesis simulations)
  double lift_height = 0.07;       ///< m, vertical lift after closing (thesis §5.4)
  double close_force = 5.0;        ///< N, force limit while closing
  double min_closed_width = 0.004; ///< m, fingers closer than this = nothing grasped

  std::vector<std::string> validate() const;
};

struct DdsConfig {
  std::string config_file;  ///< Cyclone XML; empty = deploy/cyclonedds.xml built in
};

struct PerceptionConfig {
  double min_depth = 0.2;             ///< m, readings nearer are dropped (thesis §4.2)
  double max_depth = 1.5;             ///< m, readings farther are dropped
  int average_frames = 1;             ///< nan-mean over the last N frames of a stream (10 on the real robot, §5.4)
  double average_max_age_s = 2.0;     ///< frames older than this are not averaged in
  /// m. 1 cm: the planner cannot tell an obstacle within about one voxel of the object from the
  /// object; at 2 cm the table under a low object was (tabletop GSR 26 %, 1 cm 35 %, docs/benchmarks.md).
  double octomap_resolution = 0.01;
  int octomap_pixel_stride = 2;       ///< every n-th pixel in u and v goes into the map
  /// "frame": each frame is planned against a map of that frame alone (the thesis's protocols see
  /// one view); "kept": against the map of its stream kept over its frames (planner/scene_map.hpp;
  /// frames without a stream_id still get a map of their own).
  std::string map = "frame";
  int max_image_dimension = 8192;     ///< px, larger frames are rejected as absurd
  int min_image_dimension = 8;        ///< px

  std::vector<std::string> validate() const;
};

struct NmsConfig {
  double min_distance_px = 4;  ///< thesis §5.3
  double threshold = 0.29;     ///< acceptance threshold on the confidence (thesis §5.3)
  /// Proposals handed to the planner, best first. 20: GP-net+'s best few often collide in the
  /// planner's map, and the 11th to 20th cleared 4 more objects of 30 (docs/benchmarks.md).
  int max_proposals = 20;
};

/// The analytic antipodal proposer (inference/analytic_proposer.hpp).
struct AnalyticConfig {
  int sample_stride_px = 6;            ///< contact candidates on this pixel grid
  /// Bilateral filter diameter before normals (0 = off). On by default: every real sensor's depth
  /// is noisy, and without it the analytic proposer finds little on it (docs/benchmarks.md).
  int smoothing_px = 5;
  double smoothing_depth_sigma = 0.01; ///< m, the filter's range sigma
  int normal_radius_px = 3;            ///< central differences over +-r px
  double max_depth_jump = 0.01;        ///< m, a larger jump inside the normal stencil = an edge
  double concavity_tolerance = 0.1;    ///< convex segments split where (n_q - n_p).(q - p) < -tol |q - p|
  double friction_coefficient = 0.5;   ///< antipodal test (friction cone half-angle atan(mu))
  int hinge_rotations = 12;            ///< approach directions about the closing axis (thesis §4.3)
  double max_approach_angle_deg = 80;  ///< approach vs. the camera ray to the contact
  double min_width = 0.01;             ///< m, thinner = noise on a surface, not an object
  double width_margin = 0.005;         ///< m, free space wanted beyond each contact
  double width_band = 0.015;           ///< m beside the fingers where the far side's extent is read
  double contact_tolerance = 0.003;    ///< m, points this close to the finger pad count as contact
  int min_support_points = 6;          ///< observed points between the fingers
  int neighbourhood_stride_px = 4;     ///< pixel stride when gathering points near a contact (coarse pass;
                                       ///< the best are evaluated again at every pixel)
};

/// GP-net+ (inference.proposer: gpnet).
struct GpnetConfig {
  std::string model;     ///< ONNX file from graspd-train; empty = the shipped models/gpnet.onnx
  double threshold = 0;  ///< quality a proposal needs; 0 = the model's own (chosen on validation data)
};

struct InferenceConfig {
  std::string proposer = "gpnet";  ///< "gpnet" (GP-net+, the shipped model), "analytic" or "random"
  uint64_t random_seed = 1;           ///< seed of the "random" proposer
  NmsConfig nms;
  AnalyticConfig analytic;
  GpnetConfig gpnet;
  int threads = 2;  ///< the analytic proposer's OpenMP threads; OpenCV's (GP-net+'s forward) with gpnet

  std::vector<std::string> validate() const;
};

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

  std::vector<std::string> validate() const;
  /// The OMPL planners graspd can run, by name.
  static const std::vector<std::string>& planners();
  /// The same as a list for messages: "RRTConnect, RRT, ...".
  static std::string planner_list();
};

/// The map kept over a stream's frames (planner/scene_map.hpp), in the robot's base frame.
struct SceneConfig {
  std::vector<double> workspace_min{-3.0, -3.0, -0.5};  ///< m: the map holds this box of the base frame
  std::vector<double> workspace_max{3.0, 3.0, 2.5};     ///< m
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

  std::vector<std::string> validate() const;
};

struct PlannerConfig {
  double collision_margin = 0.002;      ///< m, added around the gripper model (2 mm: a 5 mm margin rejected most grasps on lying objects)
  double sweep_step = 0.01;             ///< m between poses checked along approach and lift
  double max_upward_approach_deg = 10;  ///< approach may point at most this far above horizontal
  bool publish_colliding = false;       ///< also return grasps that collide (flagged)
  /// "free": unseen space counts as free, as in the thesis's one-view protocols; "avoid": the
  /// gripper must approach through space a frame saw (docs/service.md "Unseen space").
  std::string unseen_space = "free";
  ArmPlanningConfig arm;
  SceneConfig scene;

  std::vector<std::string> validate() const;
};

struct ServiceConfig {
  double request_timeout_s = 10.0;       ///< a request unanswered this long gets a timeout error
  double heartbeat_period_s = 0.25;      ///< workers publish a heartbeat this often
  double heartbeat_timeout_s = 3.0;      ///< silent this long = hung, killed and restarted
  double startup_timeout_s = 20.0;       ///< a started worker's first heartbeat may take this long
  double restart_backoff_initial_s = 0.2;
  double restart_backoff_max_s = 5.0;
  double stable_after_s = 10.0;          ///< running this long resets the back-off
  double status_period_s = 1.0;
  /// Requests graspd holds at once, waiting or in the pipeline; a new one beyond is refused
  /// "unavailable" (a newer frame of a stream with one waiting replaces it instead: "skipped").
  int max_in_flight = 64;
  /// Requests handed to the workers and not yet answered, per running inference worker; the others
  /// wait in the daemon, at most one per stream (docs/service.md "Overload").
  int pipeline_depth = 2;
  /// Results kept for a client that has not acknowledged them (graspd/v1/grasp_result writer,
  /// KEEP_LAST): a client that stops reading loses its oldest results instead of blocking the
  /// answers to everyone else. 0 = KEEP_ALL: a stopped client blocks each write for 1 s, then the
  /// write fails (logged and counted in the DeliveryStatus) and its answer is lost for all.
  int result_history = 256;
  double error_log_period_s = 5.0;       ///< the same kind of DDS write error is logged at most this often
  /// The workers the daemon starts (and restarts) on its own host; each one left out must join
  /// from elsewhere on the domain: started by hand or by systemd, on this host or another
  /// (docs/deploy.md "Workers on other hosts"). `graspd --workers` overrides it.
  std::vector<std::string> workers = worker_names();
  /// Inference worker processes started here when `workers` has inference: a pool that shares the
  /// requests, least-loaded first (docs/deploy.md "A pool of inference workers"). Left out of
  /// `workers`, any number join from elsewhere. `graspd --inference-workers` overrides it.
  int inference_workers = 1;

  /// perception, inference and planner: the workers in pipeline order.
  static const std::vector<std::string>& worker_names();
  std::vector<std::string> validate() const;
};

/// A worker list as `graspd --workers` takes it: names separated by commas ("perception,planner"),
/// or "none" (or nothing) for none.
/// @throws ConfigError naming an unknown or repeated worker
std::vector<std::string> parse_worker_list(const std::string& text);

/// The ROS 2 front end (docs/ros2.md): depth images and camera_info from a ROS 2 camera driver on
/// rt/ topics, the camera pose from TF, results as geometry_msgs/PoseArray and graspd_msgs/GraspArray.
/// Topic names are ROS 2 names ("/camera/depth/image_rect_raw"); on the wire they are "rt/...".
struct Ros2Config {
  bool enabled = false;                                          ///< off: graspd opens no rt/ topic
  std::string image_topic = "/camera/depth/image_rect_raw";      ///< sensor_msgs/Image, 16UC1 or 32FC1
  std::string camera_info_topic = "/camera/depth/camera_info";   ///< sensor_msgs/CameraInfo
  std::string poses_topic = "/graspd/grasp_poses";               ///< geometry_msgs/PoseArray out
  std::string grasps_topic = "/graspd/grasps";                   ///< graspd_msgs/GraspArray out
  std::string joint_states_topic = "/joint_states";              ///< sensor_msgs/JointState in (arm planning)
  std::string arm_plans_topic = "/graspd/arm_plans";             ///< graspd_msgs/ArmPlanArray out (arm planning)
  std::string base_frame = "base_link";                          ///< TF frame the grasps are reported in
  std::string camera_frame;                 ///< TF frame of the optical frame; empty = the image's frame_id
  std::vector<double> T_base_camera;        ///< 16 values, row-major: a fixed camera pose, TF not used
  double pair_tolerance_s = 0.005;          ///< image and camera_info stamps at most this far apart
  double tf_tolerance_s = 0.1;              ///< a dynamic transform at most this far from the image stamp
  double tf_cache_s = 10.0;                 ///< how much history of rt/tf is kept
  double wait_s = 0.5;                      ///< an image waits this long for its camera_info and transform
  int max_in_flight = 1;                    ///< images in the pipeline at once; newer ones replace a waiting one
  double log_period_s = 5.0;                ///< the same input problem is logged at most this often

  std::vector<std::string> validate() const;
};

/// The whole configuration.
struct Config {
  DdsConfig dds;
  GripperConfig gripper;
  PerceptionConfig perception;
  InferenceConfig inference;
  PlannerConfig planner;
  ServiceConfig service;
  Ros2Config ros2;

  /// Every problem found, one message each; empty when valid.
  std::vector<std::string> validate() const;
  /// The effective configuration as one-line YAML (flow style) for the start-up log.
  std::string summary() const;
  /// The Cyclone XML text this configuration selects: dds.config_file's, else none when
  /// CYCLONEDDS_URI is set (Cyclone reads it), else the built-in one (deploy/cyclonedds.xml).
  std::string dds_xml() const;
};

/// Loads a YAML file over the defaults (empty path = defaults) and validates it.
/// @throws ConfigError naming the file, the key and the problem
Config load_config(const std::string& path);

}  // namespace graspd
