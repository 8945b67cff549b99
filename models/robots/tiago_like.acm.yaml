# The allowed-collision matrix of tiago_like.urdf, computed by sampling (graspd kinematics::RobotGeometry::compute_allowed_collisions)
# and cached here (graspd-robot prints it); it is computed again when the URDF or the method changes.
urdf_fingerprint: "8ee8049a61c80cc1"
method: "adjacent, default, always >= 95 %, never within 0.15 m"
samples: 10000
pairs:
  - [arm_1_link, arm_2_link, adjacent]
  - [arm_1_link, base_link, never]
  - [arm_1_link, head_2_link, never]
  - [arm_1_link, torso_lift_link, adjacent]
  - [arm_2_link, arm_3_link, adjacent]
  - [arm_2_link, base_link, never]
  - [arm_3_link, arm_4_link, adjacent]
  - [arm_4_link, arm_5_link, adjacent]
  - [arm_5_link, arm_6_link, adjacent]
  - [arm_6_link, arm_7_link, adjacent]
  - [arm_7_link, gripper_link, adjacent]
  - [base_link, head_1_link, never]
  - [base_link, head_2_link, never]
  - [base_link, torso_fixed_link, adjacent]
  - [base_link, torso_lift_link, never]
  - [gripper_left_finger_link, gripper_link, adjacent]
  - [gripper_link, gripper_right_finger_link, adjacent]
  - [head_1_link, head_2_link, adjacent]
  - [head_1_link, torso_fixed_link, never]
  - [head_1_link, torso_lift_link, adjacent]
  - [head_2_link, torso_fixed_link, never]
  - [torso_fixed_link, torso_lift_link, adjacent]
