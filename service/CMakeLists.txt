# The daemon's parts that need no DDS: the supervisor (its worker processes, heartbeats,
# restarts), the dispatcher (admission, the line, exactly one answer; a header template), the
# status's content and schedule. Tested without a participant.
graspd_config_section(graspd_service_config)
add_library(graspd_supervision STATIC
  src/child_process.cpp
  src/request_tracker.cpp
  src/status.cpp
  src/supervisor.cpp)
target_include_directories(graspd_supervision PUBLIC include)
target_link_libraries(graspd_supervision PUBLIC graspd_core graspd_service_config PRIVATE graspd_warnings)
graspd_assert_no_dds(graspd_supervision)

add_library(graspd_service STATIC
  src/daemon.cpp
  src/ros2_front_end.cpp)
target_include_directories(graspd_service PUBLIC include)
target_link_libraries(graspd_service PUBLIC graspd_supervision graspd_config graspd_dds PRIVATE graspd_ros2 graspd_warnings)

add_executable(graspd main.cpp)
# graspd_gpnet_model: the daemon checks the configured model once (as the worker will load it)
# before it starts the workers.
target_link_libraries(graspd PRIVATE graspd_service graspd_gpnet_model graspd_warnings)
