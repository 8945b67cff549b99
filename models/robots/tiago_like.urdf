<?xml version="1.0"?>
<!-- graspd's TIAGo-like mobile manipulator: our own description with primitive collision shapes.
     Joint ranges, velocities and efforts are TIAGo's published ones (torso lift 0-0.35 m, arm_1 0-157.5 deg,
     arm_2 -90-62.5, arm_3 -202.5-90, arm_4 -22.5-135, arm_5 +-120, arm_6 +-81, arm_7 +-120); the link
     lengths are ours (about 0.8 m of reach from the shoulder). The gripper is graspd's one gripper model (docs/architecture.md); the
     planning group, the TCP and the home posture are in tiago_like.yaml. -->
<robot name="tiago_like">
  <link name="base_footprint"/>
  <link name="base_link">
    <inertial><origin xyz="0 0 0.04"/><mass value="28.0"/><inertia ixx="0.69323" ixy="0" ixz="0" iyy="0.69323" iyz="0" izz="1.0206"/></inertial>
    <collision><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.27" length="0.28"/></geometry></collision>
  </link>
  <!-- The fixed column ends below the shoulder at the lowest lift (the arm_1 link reaches down to 0.396 m
       in this frame there): with the top at 0.55 m the arm's shoulder stood in it whenever the torso went down. -->
  <link name="torso_fixed_link">
    <inertial><origin xyz="0 0 0.27"/><mass value="15.0"/><inertia ixx="0.49825" ixy="0" ixz="0" iyy="0.44425" iyz="0" izz="0.18625"/></inertial>
    <collision><origin xyz="0 0 0.1925" rpy="0 0 0"/><geometry><box size="0.23 0.31 0.385"/></geometry></collision>
  </link>
  <link name="torso_lift_link">
    <inertial><origin xyz="-0.03 0 -0.09"/><mass value="7.0"/><inertia ixx="0.0714" ixy="0" ixz="0" iyy="0.047133" iyz="0" izz="0.080733"/></inertial>
    <collision><origin xyz="-0.03 0 -0.09" rpy="0 0 0"/><geometry><box size="0.22 0.3 0.18"/></geometry></collision>
  </link>
  <link name="arm_1_link">
    <inertial><origin xyz="0 0 0"/><mass value="1.6"/><inertia ixx="0.0025433" ixy="0" ixz="0" iyy="0.0025433" iyz="0" izz="0.00242"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.1"/></geometry></collision>
    <collision><origin xyz="0.065 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.12"/></geometry></collision>
  </link>
  <link name="arm_2_link">
    <inertial><origin xyz="0 0 0"/><mass value="1.8"/><inertia ixx="0.0031763" ixy="0" ixz="0" iyy="0.0027225" iyz="0" izz="0.0031762"/></inertial>
    <collision><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.055" length="0.11"/></geometry></collision>
    <collision><origin xyz="0.05 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.08"/></geometry></collision>
  </link>
  <link name="arm_3_link">
    <inertial><origin xyz="0.105 0 0"/><mass value="2.0"/><inertia ixx="0.0025" ixy="0" ixz="0" iyy="0.0086" iyz="0" izz="0.0086"/></inertial>
    <collision><origin xyz="0.105 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.21"/></geometry></collision>
  </link>
  <link name="arm_4_link">
    <inertial><origin xyz="0 0 0"/><mass value="1.4"/><inertia ixx="0.0020417" ixy="0" ixz="0" iyy="0.00175" iyz="0" izz="0.0020417"/></inertial>
    <collision><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry></collision>
    <collision><origin xyz="0.08 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.045" length="0.16"/></geometry></collision>
  </link>
  <link name="arm_5_link">
    <inertial><origin xyz="0.08 0 0"/><mass value="1.6"/><inertia ixx="0.00162" ixy="0" ixz="0" iyy="0.0042233" iyz="0" izz="0.0042233"/></inertial>
    <collision><origin xyz="0.08 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.045" length="0.16"/></geometry></collision>
  </link>
  <link name="arm_6_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.3"/><inertia ixx="0.00028" ixy="0" ixz="0" iyy="0.00024" iyz="0" izz="0.00028"/></inertial>
    <collision><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.08"/></geometry></collision>
    <collision><origin xyz="0.03 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.035" length="0.06"/></geometry></collision>
  </link>
  <link name="arm_7_link">
    <inertial><origin xyz="0.02 0 0"/><mass value="0.1"/><inertia ixx="6.125e-05" ixy="0" ixz="0" iyy="4.3958e-05" iyz="0" izz="4.3958e-05"/></inertial>
    <collision><origin xyz="0.02 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.035" length="0.04"/></geometry></collision>
  </link>
  <link name="arm_tool_link"/>
  <link name="gripper_link">
    <inertial><origin xyz="0 0 0.015"/><mass value="0.6"/><inertia ixx="0.00017" ixy="0" ixz="0" iyy="0.000545" iyz="0" izz="0.000625"/></inertial>
    <collision><origin xyz="0 0 0.015" rpy="0 0 0"/><geometry><box size="0.1 0.05 0.03"/></geometry></collision>
  </link>
  <!-- The fingers of graspd's gripper model (deploy/graspd.yaml gripper: 0.08 m opening, fingers 0.05 long,
       0.01 thick, 0.02 wide, their tips 0.01 m past the TCP): each on a prismatic joint that closes it
       towards the other, 0 = fully open (the planner holds them there: the arm moves with the gripper open). -->
  <link name="gripper_left_finger_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="1.2e-05" ixy="0" ixz="0" iyy="1.1e-05" iyz="0" izz="2.1e-06"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.01 0.02 0.05"/></geometry></collision>
  </link>
  <link name="gripper_right_finger_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="1.2e-05" ixy="0" ixz="0" iyy="1.1e-05" iyz="0" izz="2.1e-06"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.01 0.02 0.05"/></geometry></collision>
  </link>
  <link name="head_1_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.6"/><inertia ixx="0.000875" ixy="0" ixz="0" iyy="0.000875" iyz="0" izz="0.00075"/></inertial>
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry></collision>
  </link>
  <link name="head_2_link">
    <inertial><origin xyz="0.04 0 0.08"/><mass value="0.8"/><inertia ixx="0.0064333" ixy="0" ixz="0" iyy="0.0045933" iyz="0" izz="0.0071733"/></inertial>
    <collision><origin xyz="0.04 0 0.08" rpy="0 0 0"/><geometry><box size="0.2 0.26 0.17"/></geometry></collision>
  </link>
  <link name="head_camera_link"/>
  <link name="head_camera_optical_frame"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/><child link="base_link"/>
    <origin xyz="0 0 0.0985" rpy="0 0 0"/>
  </joint>
  <joint name="torso_fixed_joint" type="fixed">
    <parent link="base_link"/><child link="torso_fixed_link"/>
    <origin xyz="-0.062 0 0.193" rpy="0 0 0"/>
  </joint>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="torso_fixed_link"/><child link="torso_lift_link"/>
    <origin xyz="0 0 0.597" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.000000" upper="0.350000" velocity="0.07" effort="2000"/>
  </joint>
  <joint name="arm_1_joint" type="revolute">
    <parent link="torso_lift_link"/><child link="arm_1_link"/>
    <origin xyz="0.155 -0.014 -0.151" rpy="0 0 -1.5708"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.000000" upper="2.748894" velocity="1.95" effort="43"/>
  </joint>
  <joint name="arm_2_joint" type="revolute">
    <parent link="arm_1_link"/><child link="arm_2_link"/>
    <origin xyz="0.125 0 -0.0015" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.570796" upper="1.090831" velocity="1.95" effort="43"/>
  </joint>
  <joint name="arm_3_joint" type="revolute">
    <parent link="arm_2_link"/><child link="arm_3_link"/>
    <origin xyz="0.09 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.534292" upper="1.570796" velocity="2.35" effort="26"/>
  </joint>
  <joint name="arm_4_joint" type="revolute">
    <parent link="arm_3_link"/><child link="arm_4_link"/>
    <origin xyz="0.21 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.392699" upper="2.356194" velocity="2.35" effort="26"/>
  </joint>
  <joint name="arm_5_joint" type="revolute">
    <parent link="arm_4_link"/><child link="arm_5_link"/>
    <origin xyz="0.16 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="1.95" effort="3"/>
  </joint>
  <joint name="arm_6_joint" type="revolute">
    <parent link="arm_5_link"/><child link="arm_6_link"/>
    <origin xyz="0.16 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.413717" upper="1.413717" velocity="1.76" effort="6.6"/>
  </joint>
  <joint name="arm_7_joint" type="revolute">
    <parent link="arm_6_link"/><child link="arm_7_link"/>
    <origin xyz="0.06 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="1.76" effort="6.6"/>
  </joint>
  <joint name="arm_tool_joint" type="fixed">
    <parent link="arm_7_link"/><child link="arm_tool_link"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="gripper_joint" type="fixed">
    <parent link="arm_tool_link"/><child link="gripper_link"/>
    <origin xyz="0 0 0" rpy="0 1.5708 0"/>
  </joint>
  <joint name="gripper_left_finger_joint" type="prismatic">
    <parent link="gripper_link"/><child link="gripper_left_finger_link"/>
    <origin xyz="-0.045 0 0.055" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.04" velocity="0.05" effort="16.0"/>
  </joint>
  <joint name="gripper_right_finger_joint" type="prismatic">
    <parent link="gripper_link"/><child link="gripper_right_finger_link"/>
    <origin xyz="0.045 0 0.055" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.04" velocity="0.05" effort="16.0"/>
  </joint>
  <joint name="head_1_joint" type="revolute">
    <parent link="torso_lift_link"/><child link="head_1_link"/>
    <origin xyz="0.182 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.308997" upper="1.308997" velocity="3.0" effort="5.2"/>
  </joint>
  <joint name="head_2_joint" type="revolute">
    <parent link="head_1_link"/><child link="head_2_link"/>
    <origin xyz="0.005 0 0.098" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.134464" upper="0.785398" velocity="3.0" effort="2.8"/>
  </joint>
  <joint name="head_camera_joint" type="fixed">
    <parent link="head_2_link"/><child link="head_camera_link"/>
    <origin xyz="0.107 0 0.0802" rpy="0 0 0"/>
  </joint>
  <joint name="head_camera_optical_joint" type="fixed">
    <parent link="head_camera_link"/><child link="head_camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5708 0 -1.5708"/>
  </joint>
</robot>
