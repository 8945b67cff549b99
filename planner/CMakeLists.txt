add_library(graspd_planner STATIC
  src/grasp_checker.cpp
  src/planner_node.cpp)
target_include_directories(graspd_planner PUBLIC include)
target_link_libraries(graspd_planner
  PUBLIC graspd_common graspd_octomap
  PRIVATE graspd_warnings)

add_executable(graspd-planner main.cpp)
target_link_libraries(graspd-planner PRIVATE graspd_planner graspd_warnings)
