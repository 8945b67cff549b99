# datagen: the GP-net+ training data generator (thesis alg. 5.1-5.3): antipodal grasps per object,
# their checks against the scene, labels projected into rendered noisy images. DDS-free.
add_library(graspd_datagen STATIC
  src/antipodal.cpp
  src/hinge.cpp
  src/image_labels.cpp
  src/scene_labels.cpp)
target_include_directories(graspd_datagen PUBLIC include)
target_link_libraries(graspd_datagen PUBLIC graspd_core graspd_sim opencv_core PRIVATE opencv_imgproc graspd_warnings)
graspd_assert_no_dds(graspd_datagen)
