# How graspd plans with tiago_like.urdf. Paths are relative to this file.
urdf: tiago_like.urdf
planning_group:
  # the kinematic chain IK solves for: the torso lift and the 7-DoF arm
  base_link: base_footprint
  tip_link: gripper_link
  # the grasp frame (z the approach, x the closing axis) in the tip link's frame: the TCP
  # between the fingers, 3 cm of palm and 4 cm of finger (the tips reach 1 cm past it) in front of
  # the wrist flange
  tcp: {xyz: [0.0, 0.0, 0.07], rpy: [0.0, 0.0, 0.0]}
# the head camera's optical frame (z forward, x right, y down): the simulated robot renders from it,
# its head turned towards what it looks at
camera_frame: head_camera_optical_frame
# the posture the arm starts from when no joint state arrives (TIAGo's "home": the arm tucked)
home:
  torso_lift_joint: 0.15
  arm_1_joint: 0.20
  arm_2_joint: -1.34
  arm_3_joint: -0.20
  arm_4_joint: 1.94
  arm_5_joint: -1.57
  arm_6_joint: 1.37
  arm_7_joint: 0.0
# rad/s^2 (m/s^2 for the torso lift) for the time parameterisation: a URDF has no acceleration limits;
# ours, gentle for an arm on a mobile base
max_acceleration:
  default: 1.0
  torso_lift_joint: 0.1
