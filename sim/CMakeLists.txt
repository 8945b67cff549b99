# sim: procedural objects and scenes, the Embree depth camera and its noise model.
find_package(embree 3 REQUIRED)

add_library(graspd_sim STATIC
  src/depth_camera.cpp
  src/depth_noise.cpp
  src/mesh.cpp
  src/tabletop.cpp)
target_include_directories(graspd_sim PUBLIC include)
target_link_libraries(graspd_sim
  PUBLIC graspd_common opencv_core
  PRIVATE embree opencv_imgproc OpenMP::OpenMP_CXX graspd_warnings)

add_executable(graspd-sim graspd_sim.cpp)
target_link_libraries(graspd-sim PRIVATE graspd_sim graspd_client opencv_imgcodecs graspd_warnings)
