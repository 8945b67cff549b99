# graspd_inference: the proposers and the inference stage, no DDS; graspd_inference_node: the
# worker's DDS adapter around them.
add_library(graspd_inference STATIC
  src/analytic_proposer.cpp
  src/inference_stage.cpp
  src/nms.cpp
  src/proposer.cpp
  src/random_proposer.cpp)
target_include_directories(graspd_inference PUBLIC include)
target_link_libraries(graspd_inference
  PUBLIC graspd_core opencv_core
  PRIVATE opencv_imgproc OpenMP::OpenMP_CXX graspd_warnings)

add_library(graspd_inference_node STATIC src/inference_node.cpp)
target_link_libraries(graspd_inference_node PUBLIC graspd_inference graspd_dds PRIVATE graspd_warnings)

add_executable(graspd-inference main.cpp)
target_link_libraries(graspd-inference PRIVATE graspd_inference_node graspd_warnings)
graspd_assert_no_dds(graspd_inference)
