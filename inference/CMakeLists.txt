add_library(graspd_inference STATIC
  src/analytic_proposer.cpp
  src/inference_node.cpp
  src/nms.cpp
  src/proposer.cpp
  src/random_proposer.cpp)
target_include_directories(graspd_inference PUBLIC include)
target_link_libraries(graspd_inference
  PUBLIC graspd_common opencv_core
  PRIVATE opencv_imgproc OpenMP::OpenMP_CXX graspd_warnings)

add_executable(graspd-inference main.cpp)
target_link_libraries(graspd-inference PRIVATE graspd_inference graspd_warnings)
