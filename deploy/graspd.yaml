# graspd configuration: every key with its default. Pass with --config deploy/graspd.yaml.
# Units are SI (metres, radians unless a key says _deg, seconds, newtons).
dds:
  config_file: ""              # Cyclone XML; empty = deploy/cyclonedds.xml (built in)
gripper:                       # PAL-like parallel jaw (docs/architecture.md)
  max_opening: 0.08
  pregrasp_opening: 0          # opening it approaches and closes from; 0 = max_opening (fully open)
  finger_length: 0.05
  finger_thickness: 0.01
  finger_width: 0.02
  fingertip_offset: 0.01       # fingertips reach this far past the TCP along the approach
  palm_depth: 0.03
  palm_width: 0.05
  pregrasp_offset: 0.10        # thesis simulations
  lift_height: 0.07
  close_force: 5.0
  min_closed_width: 0.004
perception:
  min_depth: 0.2               # thesis §4.2
  max_depth: 2.0              # m; the thesis's 1.5 is the shipped model's range, gpnet.far_model reads beyond it
  average_frames: 1            # 10 on the thesis's real robot (§5.4)
  average_max_age_s: 2.0
  octomap_resolution: 0.005    # m; a voxel counts as solid up to its faces (planner.object_tolerance: what is the object)
  octomap_pixel_stride: 2
  map: frame                   # frame: plan each frame against its own map | kept: its stream's map over frames
  sight_hole_fill_px: 8        # px: a pixel without a reading saw as far as the nearest reading this near (planner.unseen_space; 0: nothing)
  sight_wide_holes: seen_through  # a wider hole: seen_through (nothing was in range, as in graspd-sim) | unseen (nothing seen along it)
  max_image_dimension: 8192
  min_image_dimension: 8
inference:
  proposer: gpnet              # gpnet (GP-net+, models/gpnet.onnx) | analytic | random (the benchmark floor)
  random_seed: 1
  threads: 2                   # analytic: OpenMP threads; gpnet: OpenCV DNN threads
  nms:                         # thesis §5.3
    min_distance_px: 4
    threshold: 0.29
    max_proposals: 20
  gpnet:
    model: ""                  # ONNX file from graspd-train; empty = the shipped models/gpnet.onnx
    far_model: ""              # readings beyond the model's range: empty = the shipped models/gpnet_far.onnx (with the shipped model), none = off
    threshold: 0               # quality a proposal needs; 0 = the model's own (chosen on validation data)
    refine:                    # each grasp refined against the depth (docs/benchmarks.md: off, it measured worse)
      enabled: false
      max_turn_deg: 45         # a grasp the surface would turn farther is dropped
      normal_radius: 0.006     # m around the contact the surface is fitted over
      search_radius_px: 6      # the contact may move this far to the surface square to the network's axis
  analytic:
    sample_stride_px: 6
    smoothing_px: 5            # bilateral filter before normals: every real sensor's depth is noisy (0 = off)
    smoothing_depth_sigma: 0.01
    normal_radius_px: 3
    max_depth_jump: 0.01
    concavity_tolerance: 0.1
    friction_coefficient: 0.5
    hinge_rotations: 12        # thesis §4.3
    max_approach_angle_deg: 80
    min_width: 0.01
    width_margin: 0.005
    width_band: 0.015
    contact_tolerance: 0.003
    min_support_points: 6
    neighbourhood_stride_px: 4  # coarse pass; the best are evaluated again at every pixel
planner:
  collision_margin: 0.002
  object_tolerance: 0.009      # m: a voxel this near what the fingers hold is taken for it (or half a voxel's diagonal; beyond the far pad only that)
  sweep_step: 0.01
  max_upward_approach_deg: 10
  publish_colliding: false
  unseen_space: prefer         # prefer: approaches through seen space first, then the others | avoid: only those | contact | free (the thesis)
  back_off: 0.005              # m: a grasp that collides is tried this far back along its approach (within gripper.fingertip_offset)
  turn_step_deg: 15            # a grasp still not clear is tried turned about its closing axis in these steps (0: not; the arm turns its own)
  max_turn_deg: 90             #   up to this far either way, nearest first,
  turn_until_clear: 3          #   until this many grasps are clear (the best ones are then known)
  turn_unseen_space: avoid     #   how a turned grasp treats unseen space (as unseen_space): the turn sweeps where the camera may not have seen
  support:                     # a surface seen from above (table top, shelf board): its body under the face is solid where not seen free
    thickness: 0.02            # m under the face (0: off)
    min_area: 0.02             # m^2 of horizontal voxels a layer needs to be a support (more than an object's top)
  arm:                         # the arm's motion for the best grasps (docs/service.md "Arm plans")
    enabled: false             # off: grasps are checked for the free gripper only, as in the thesis
    robot: ""                  # robot description YAML; "" = models/robots/tiago_like.yaml
    top_k: 5                   # collision-free grasps planned per frame, best first
    time_budget_s: 0.5         # for all of a frame's plans together
    grasp_time_budget_s: 0.25  # at most for one grasp
    threads: 2
    planner: RRTConnect        # OMPL: RRTConnect, RRT, BiTRRT, KPIECE1, LBKPIECE1, PRM
    motion_resolution: 0.004   # m a point of the robot moves between checks near obstacles (below the voxel)
    cartesian_step: 0.005      # m between the IK waypoints of the approach and the lift
    joint_state_max_age_s: 1.0 # plan from the newest graspd/v1/joint_state this fresh, else from home
    turn_step_deg: 15          # a contact's orientations the arm tries: turned about the closing axis
    max_turn_deg: 90           #   in these steps up to this far either way (step 0: the proposer's only),
    flip: true                 #   and each turned 180 deg about the approach (the same grasp, the wrist turned)
    turn_ik_attempts: 2        # IK solutions tried at a turned orientation (the proposer's gets 6)
    ik_time_budget_s: 0.005    # s for one IK solve at the grasp, restarts included
    ik_max_attempts: 0         # attempts of that solve at most (0: as many as the time allows)
    unseen_space: free         # obstacle: in a kept map the arm moves through seen-free space only (docs/service.md)
    self_padding: 0.05         # m around the robot's links at the start where unseen space is no obstacle
    shoulder_space: 0.3        # m around the shoulder at the start, too: the head camera cannot see below itself
  scene:                       # the map of a stream kept over its frames (perception.map: kept)
    workspace_min: [-3.0, -3.0, -0.5]  # m, base frame: the box the map holds
    workspace_max: [3.0, 3.0, 2.5]
    resolution: 0.01           # m: the kept map's voxels, and the map the arm's links are checked in (a frame's own: perception.octomap_resolution)
    max_voxels: 2000000        # a frame that could grow a map past this is not inserted (logged)
    max_range: 3.0             # m: readings farther are not used
    max_camera_jump: 0.5       # m: a frame whose camera moved farther since the last one fused is not fused
    self_filter: true          # with planner.arm.enabled: the robot's own links are cut out of each frame's map
    self_filter_padding: 0.03  # m around them
service:
  request_timeout_s: 10.0
  heartbeat_period_s: 0.25
  heartbeat_timeout_s: 3.0
  restart_backoff_initial_s: 0.2
  restart_backoff_max_s: 5.0
  stable_after_s: 10.0
  status_period_s: 1.0
  max_in_flight: 64            # requests held at once (waiting + in the pipeline); more are refused "unavailable"
  pipeline_depth: 2            # of those, handed to the workers per inference worker; the rest wait, one per stream
  result_history: 256          # results kept for a client that stopped reading (0 = keep all: it blocks writes)
  startup_timeout_s: 20.0      # a started worker's first heartbeat may take this long
  error_log_period_s: 5.0      # a failed DDS write, or a skipped frame, is logged at most this often (all are counted)
  workers: [perception, inference, planner]  # started here; one left out joins from elsewhere (docs/deploy.md)
  inference_workers: 1         # inference processes started here: a pool sharing the requests, least-loaded first
ros2:                          # the ROS 2 front end (docs/ros2.md); topic names are ROS 2 names
  enabled: false               # true: read a ROS 2 depth camera on rt/ topics, answer as ROS 2 messages
  image_topic: /camera/depth/image_rect_raw    # sensor_msgs/Image, 16UC1 (mm) or 32FC1 (m)
  camera_info_topic: /camera/depth/camera_info # sensor_msgs/CameraInfo of the same stamp
  poses_topic: /graspd/grasp_poses             # geometry_msgs/PoseArray out (base frame, best first)
  grasps_topic: /graspd/grasps                 # graspd_msgs/GraspArray out (ros2/graspd_msgs)
  joint_states_topic: /joint_states            # sensor_msgs/JointState in: the arm is planned from it (planner.arm)
  arm_plans_topic: /graspd/arm_plans           # graspd_msgs/ArmPlanArray out: the arm's trajectories (planner.arm)
  base_frame: base_link        # TF frame the grasps are reported in
  camera_frame: ""             # TF frame of the depth optical frame; empty = the image's frame_id
  T_base_camera: []            # 16 values, row-major: a fixed camera, TF not read
  pair_tolerance_s: 0.005      # image and camera_info stamps at most this far apart
  tf_tolerance_s: 0.1          # a dynamic transform at most this far from the image stamp
  tf_cache_s: 10.0
  wait_s: 0.5                  # an image waits this long for its camera_info and transform
  max_in_flight: 1             # images in the pipeline at once; a newer one replaces one waiting
  log_period_s: 5.0            # the same input problem is logged at most this often
