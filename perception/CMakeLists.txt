# graspd_perception: the algorithms (validation, averaging, the perception stage, the OctoMap),
# no DDS; graspd_perception_node: the worker's DDS adapter around them.
graspd_config_section(graspd_perception_config)
add_library(graspd_perception STATIC
  src/collision_map.cpp
  src/depth_frame.cpp
  src/frame_averager.cpp
  src/perception_stage.cpp)
target_include_directories(graspd_perception PUBLIC include)
target_link_libraries(graspd_perception
  PUBLIC graspd_core graspd_perception_config opencv_core tl::expected
  PRIVATE opencv_imgproc opencv_calib3d graspd_octomap graspd_warnings)

add_library(graspd_perception_node STATIC src/perception_node.cpp)
target_link_libraries(graspd_perception_node
  PUBLIC graspd_perception graspd_config graspd_dds
  PRIVATE graspd_octomap graspd_warnings)

add_executable(graspd-perception main.cpp)
target_link_libraries(graspd-perception PRIVATE graspd_perception_node graspd_warnings)
graspd_assert_no_dds(graspd_perception)
