add_library(graspd_service STATIC
  src/child_process.cpp
  src/daemon.cpp
  src/request_tracker.cpp
  src/ros2_front_end.cpp)
target_include_directories(graspd_service PUBLIC include)
target_link_libraries(graspd_service PUBLIC graspd_dds PRIVATE graspd_ros2 graspd_warnings)

add_executable(graspd main.cpp)
# graspd_inference: the daemon builds the configured proposer once (a GP-net+ model is checked) before it starts the workers.
target_link_libraries(graspd PRIVATE graspd_service graspd_inference graspd_warnings)
