# ros2: graspd's ROS 2 front end without DDS entities — topic names, a TF buffer, pairing images
# with camera_info and turning them into DepthFrames, and results into PoseArray / GraspArray.
# (graspd_msgs/ is the ROS 2 interface package for colcon; graspd's build does not use it.)
graspd_config_section(graspd_ros2_config)
add_library(graspd_ros2 STATIC
  src/frame_assembler.cpp
  src/messages.cpp
  src/names.cpp
  src/transform_buffer.cpp)
target_include_directories(graspd_ros2 PUBLIC include)
target_link_libraries(graspd_ros2 PUBLIC graspd_dds graspd_ros2_config tl::expected PRIVATE graspd_warnings)
