# graspd_inference: the proposers and the inference stage, no DDS; graspd_inference_node: the
# worker's DDS adapter around them; graspd_gpnet_input: GP-net+'s input and output conventions,
# shared with the trainer (train/), OpenCV core only.
add_library(graspd_gpnet_input STATIC src/gpnet_input.cpp)
target_include_directories(graspd_gpnet_input PUBLIC include)
target_link_libraries(graspd_gpnet_input PUBLIC opencv_core PRIVATE opencv_imgproc graspd_warnings)
graspd_assert_no_dds(graspd_gpnet_input)

# graspd_gpnet_model: a GP-net+ model file (its metadata, the checks, OpenCV DNN's loading): what
# the daemon checks a model with, without the proposers.
graspd_config_section(graspd_inference_config)
add_library(graspd_gpnet_model STATIC src/gpnet_model.cpp)
target_include_directories(graspd_gpnet_model PUBLIC include)
target_link_libraries(graspd_gpnet_model
  PUBLIC graspd_core graspd_inference_config graspd_gpnet_input opencv_core opencv_dnn
  PRIVATE onnx_proto graspd_warnings)
graspd_assert_no_dds(graspd_gpnet_model)

add_library(graspd_inference STATIC
  src/analytic_proposer.cpp
  src/gpnet_proposer.cpp
  src/inference_stage.cpp
  src/nms.cpp
  src/proposer.cpp
  src/random_proposer.cpp
  src/refinement.cpp)
target_include_directories(graspd_inference PUBLIC include)
# GP-net+ runs in OpenCV DNN; its model's metadata is read with ONNX's own protobuf classes.
target_link_libraries(graspd_inference
  PUBLIC graspd_core graspd_gpnet_input graspd_gpnet_model opencv_core
  PRIVATE opencv_imgproc opencv_dnn OpenMP::OpenMP_CXX graspd_warnings)

add_library(graspd_inference_node STATIC src/inference_node.cpp)
target_link_libraries(graspd_inference_node PUBLIC graspd_inference graspd_config graspd_dds PRIVATE graspd_warnings)

add_executable(graspd-inference main.cpp)
target_link_libraries(graspd-inference PRIVATE graspd_inference_node graspd_warnings)
graspd_assert_no_dds(graspd_inference)
