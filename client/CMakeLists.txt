# The client library knows the IDL and the public topics, never the workers. Its file formats
# (depth images, camera JSON, result JSON, overlays) are a library of their own without DDS, which
# the in-process benchmark and the tests' scenes use too.
add_library(graspd_client_files STATIC src/files.cpp)
target_include_directories(graspd_client_files PUBLIC include)
target_link_libraries(graspd_client_files
  PUBLIC graspd_core opencv_core tl::expected nlohmann_json::nlohmann_json
  PRIVATE opencv_imgproc opencv_imgcodecs graspd_octomap graspd_warnings)
graspd_assert_no_dds(graspd_client_files)

add_library(graspd_client STATIC
  src/client.cpp
  src/ros2_camera.cpp)
target_link_libraries(graspd_client
  PUBLIC graspd_client_files graspd_dds
  PRIVATE graspd_ros2 graspd_octomap opencv_imgproc graspd_warnings)

add_executable(graspctl graspctl.cpp)
target_link_libraries(graspctl PRIVATE graspd_client graspd_octomap opencv_imgcodecs graspd_warnings)

# An independent client on another DDS stack: it shares the IDL with graspd and nothing else.
if(GRASPD_FASTDDS_CLIENT)
  add_subdirectory(fastdds)
endif()
