# ROS 2 interface package of graspd (built by colcon in a ROS 2 workspace, not by graspd's build).
# The wire types are idl/ros2.idl in the graspd repository; the two must match field for field.
cmake_minimum_required(VERSION 3.8)
project(graspd_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(std_msgs REQUIRED)
find_package(trajectory_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Grasp.msg"
  "msg/GraspArray.msg"
  "msg/ArmPlan.msg"
  "msg/ArmPlanArray.msg"
  DEPENDENCIES geometry_msgs std_msgs trajectory_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
