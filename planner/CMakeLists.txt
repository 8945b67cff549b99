# graspd_planner: the collision checks and the planner stage, no DDS; graspd_planner_node: the
# worker's DDS adapter around them.
find_package(fcl REQUIRED)
# OMPL's config names Boost libraries by path that Debian may not install (docs/architecture.md, "Facts about the dependencies"): link libompl alone.
find_package(ompl REQUIRED)
set(GRASPD_OMPL_LIBRARY "")
foreach(lib ${OMPL_LIBRARIES})
  if(lib MATCHES "libompl\\.so")
    set(GRASPD_OMPL_LIBRARY ${lib})
  endif()
endforeach()
if(NOT GRASPD_OMPL_LIBRARY)
  message(FATAL_ERROR "OMPL_LIBRARIES (${OMPL_LIBRARIES}) names no libompl.so")
endif()
find_package(nanoflann REQUIRED)
graspd_config_section(graspd_planner_config)
add_library(graspd_planner STATIC
  src/arm_collision.cpp
  src/arm_planner.cpp
  src/arm_robot.cpp
  src/ompl_comparison.cpp
  src/ompl_setup.cpp
  src/grasp_checker.cpp
  src/supports.cpp
  src/planner_stage.cpp
  src/scene.cpp
  src/scene_map.cpp
  src/self_filter.cpp)
target_include_directories(graspd_planner PUBLIC include)
target_link_libraries(graspd_planner
  PUBLIC graspd_core graspd_planner_config graspd_perception_config graspd_kinematics graspd_octomap
  PRIVATE fcl ${GRASPD_OMPL_LIBRARY} nanoflann::nanoflann spdlog::spdlog graspd_warnings)
target_include_directories(graspd_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})  # not its /usr/include

add_library(graspd_planner_node STATIC src/planner_node.cpp src/arm_plan_wire.cpp)
target_link_libraries(graspd_planner_node PUBLIC graspd_planner graspd_config graspd_dds PRIVATE graspd_warnings)

add_executable(graspd-planner main.cpp)
target_link_libraries(graspd-planner PRIVATE graspd_planner_node graspd_warnings)
graspd_assert_no_dds(graspd_planner)
