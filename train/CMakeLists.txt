# train: GP-net+'s trainer, libtorch on the CPU (docs/architecture.md). Its own folder and targets: nothing of
# the service links libtorch; the inference process runs the exported ONNX model with OpenCV DNN.
#   graspd_train_core  the network's operations, the dataset's batches, the ONNX writer (no torch)
#   graspd-train       the command (torch: the module, the loss, the training loop)

add_library(graspd_train_core STATIC src/gpnet_net.cpp src/onnx_export.cpp src/training_data.cpp)
target_include_directories(graspd_train_core PUBLIC src)
target_link_libraries(graspd_train_core
  PUBLIC graspd_gpnet_input graspd_dataset_format tl::expected
  PRIVATE onnx_proto graspd_warnings)
graspd_assert_no_dds(graspd_train_core)

# torch's headers take ~30 s a file: two files include them.
add_library(graspd_train_torch STATIC src/gpnet_model.cpp)
target_link_libraries(graspd_train_torch PUBLIC graspd_train_core ${TORCH_LIBRARIES} PRIVATE opencv_dnn graspd_warnings)
target_compile_options(graspd_train_torch PUBLIC ${TORCH_CXX_FLAGS})

add_executable(graspd-train graspd_train.cpp)
target_link_libraries(graspd-train PRIVATE graspd_train_torch graspd_inference graspd_core graspd_source_commit
  opencv_imgproc opencv_imgcodecs graspd_warnings)
