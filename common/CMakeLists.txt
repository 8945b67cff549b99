# common: the DDS layer, configuration, geometry, logging: what every component uses.
file(READ ${GRASPD_SOURCE_DIR}/deploy/cyclonedds.xml GRASPD_CYCLONE_XML)
configure_file(cyclonedds_xml.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/gen/cyclonedds_xml.hpp @ONLY)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/gen/graspd_version.hpp.tmp
     "#pragma once\nnamespace graspd { inline constexpr const char* kGraspdVersion = \"${PROJECT_VERSION}\"; }\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/gen/graspd_version.hpp.tmp
               ${CMAKE_CURRENT_BINARY_DIR}/gen/graspd_version.hpp COPYONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${GRASPD_SOURCE_DIR}/deploy/cyclonedds.xml)

add_library(graspd_common STATIC
  src/config.cpp
  src/dds.cpp
  src/geometry.cpp
  src/grasp.cpp
  src/latency.cpp
  src/runtime.cpp
  src/worker.cpp)
target_include_directories(graspd_common
  PUBLIC include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(graspd_common
  PUBLIC graspd_idl Eigen3::Eigen spdlog::spdlog CLI11::CLI11
  PRIVATE yaml-cpp graspd_warnings)
