add_library(graspd_perception STATIC
  src/collision_map.cpp
  src/depth_frame.cpp
  src/frame_averager.cpp
  src/perception_node.cpp)
target_include_directories(graspd_perception PUBLIC include)
target_link_libraries(graspd_perception
  PUBLIC graspd_common opencv_core tl::expected
  PRIVATE opencv_imgproc opencv_calib3d graspd_octomap graspd_warnings)

add_executable(graspd-perception main.cpp)
target_link_libraries(graspd-perception PRIVATE graspd_perception graspd_warnings)
