# common: what every component uses, in two libraries so that the algorithms build without DDS.
#   graspd_core  configuration, geometry, the gripper model, grasps, latency, logging and signals
#   graspd_dds   the Cyclone DDS layer: RAII entities, wire conversions, the worker link
file(READ ${GRASPD_SOURCE_DIR}/deploy/cyclonedds.xml GRASPD_CYCLONE_XML)
configure_file(cyclonedds_xml.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/gen/cyclonedds_xml.hpp @ONLY)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/gen/graspd_version.hpp.tmp
     "#pragma once\nnamespace graspd { inline constexpr const char* kGraspdVersion = \"${PROJECT_VERSION}\"; }\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/gen/graspd_version.hpp.tmp
               ${CMAKE_CURRENT_BINARY_DIR}/gen/graspd_version.hpp COPYONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${GRASPD_SOURCE_DIR}/deploy/cyclonedds.xml)

add_library(graspd_core STATIC
  src/config.cpp
  src/geometry.cpp
  src/grasp.cpp
  src/gripper.cpp
  src/latency.cpp
  src/runtime.cpp)
target_include_directories(graspd_core
  PUBLIC include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(graspd_core
  PUBLIC Eigen3::Eigen spdlog::spdlog CLI11::CLI11
  PRIVATE yaml-cpp graspd_warnings)

add_library(graspd_dds STATIC
  src/dds.cpp
  src/grasp_wire.cpp
  src/worker.cpp)
target_link_libraries(graspd_dds
  PUBLIC graspd_core graspd_idl
  PRIVATE graspd_warnings)
