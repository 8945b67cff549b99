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
  src/fingerprint.cpp
  src/geometry.cpp
  src/grasp.cpp
  src/gripper.cpp
  src/latency.cpp
  src/paths.cpp
  src/runtime.cpp
  src/sight_lines.cpp)
target_include_directories(graspd_core
  PUBLIC include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(graspd_core
  PUBLIC Eigen3::Eigen spdlog::spdlog CLI11::CLI11
  PRIVATE yaml-cpp graspd_warnings)
# paths.cpp: an installed graspd reads its data from <bin>/<this>; a built one from the source tree.
file(RELATIVE_PATH GRASPD_INSTALL_DATA_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/graspd)
target_compile_definitions(graspd_core PRIVATE GRASPD_SOURCE_DIR="${GRASPD_SOURCE_DIR}"
                                              GRASPD_INSTALL_DATA_FROM_BIN="${GRASPD_INSTALL_DATA_FROM_BIN}")

add_library(graspd_dds STATIC
  src/dds.cpp
  src/grasp_wire.cpp
  src/peer_mismatch.cpp
  src/worker.cpp)
target_link_libraries(graspd_dds
  PUBLIC graspd_core graspd_idl
  PRIVATE graspd_warnings)

# graspd::source_commit(): the commit, regenerated at every build (changed only when the commit is).
set(GRASPD_SOURCE_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/gen/source_commit.cpp)
add_custom_target(graspd_source_commit_cpp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${GRASPD_SOURCE_DIR} -DOUT=${GRASPD_SOURCE_COMMIT_CPP}
          -P ${GRASPD_SOURCE_DIR}/cmake/write_source_commit.cmake
  BYPRODUCTS ${GRASPD_SOURCE_COMMIT_CPP}
  COMMENT "source commit"
  VERBATIM)
add_library(graspd_source_commit STATIC ${GRASPD_SOURCE_COMMIT_CPP})
add_dependencies(graspd_source_commit graspd_source_commit_cpp)
target_include_directories(graspd_source_commit PUBLIC include)
