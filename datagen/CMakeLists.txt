# datagen: the GP-net+ training data generator (thesis alg. 5.1-5.3): antipodal grasps per object,
# their checks against the scene, labels projected into rendered noisy images. DDS-free.
#   graspd_dataset_format  the on-disk format alone (no simulation): what the trainer links
#   graspd_datagen         the generator
#   graspd-datagen         the command: generate, show, info
add_library(graspd_dataset_format STATIC src/dataset_format.cpp)
target_include_directories(graspd_dataset_format PUBLIC include)
target_link_libraries(graspd_dataset_format
  PUBLIC graspd_core opencv_core nlohmann_json::nlohmann_json tl::expected
  PRIVATE graspd_formats opencv_imgcodecs graspd_warnings)
graspd_assert_no_dds(graspd_dataset_format)

add_library(graspd_datagen STATIC
  src/antipodal.cpp
  src/dataset.cpp
  src/hinge.cpp
  src/image_labels.cpp
  src/scene_labels.cpp)
target_include_directories(graspd_datagen PUBLIC include)
target_link_libraries(graspd_datagen
  PUBLIC graspd_core graspd_sim graspd_dataset_format opencv_core
  PRIVATE graspd_formats opencv_imgproc graspd_warnings)
graspd_assert_no_dds(graspd_datagen)

add_executable(graspd-datagen graspd_datagen.cpp)
target_link_libraries(graspd-datagen PRIVATE graspd_datagen graspd_formats graspd_source_commit opencv_imgcodecs
  OpenMP::OpenMP_CXX graspd_warnings)
