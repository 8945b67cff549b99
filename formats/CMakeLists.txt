# formats: what a user hands graspd and gets back, as values and as files, without DDS: the frame
# and its camera, the result and its arm plans, the status; the depth images, the camera and result
# JSON, the overlay and the map file. The client turns them into the IDL's types and back; the
# in-process benchmark, the simulator's tools, the dataset writer, the fuzz harnesses and the
# tests' scenes use them without a participant.
add_library(graspd_formats STATIC
  src/files.cpp
  src/frame.cpp
  src/overlay.cpp
  src/result.cpp)
target_include_directories(graspd_formats PUBLIC include)
target_link_libraries(graspd_formats
  PUBLIC graspd_core opencv_core tl::expected nlohmann_json::nlohmann_json
  PRIVATE opencv_imgproc opencv_imgcodecs graspd_octomap graspd_warnings)
graspd_assert_no_dds(graspd_formats)
