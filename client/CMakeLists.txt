# The client library knows the IDL and the public topics, never the workers; what it sends and
# returns are formats/ values.
add_library(graspd_client STATIC
  src/client.cpp
  src/ros2_camera.cpp)
target_include_directories(graspd_client PUBLIC include)
target_link_libraries(graspd_client
  PUBLIC graspd_formats graspd_dds
  PRIVATE graspd_config graspd_ros2 graspd_octomap opencv_imgproc graspd_warnings)

add_executable(graspctl graspctl.cpp)
target_link_libraries(graspctl PRIVATE graspd_client graspd_octomap opencv_imgcodecs graspd_warnings)

# An independent client on another DDS stack: it shares the IDL with graspd and nothing else.
if(GRASPD_FASTDDS_CLIENT)
  add_subdirectory(fastdds)
endif()
