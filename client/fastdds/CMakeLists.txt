# graspd-fastdds-client: a graspd client on eProsima Fast DDS 2.9 that shares only the IDL with
# graspd. It must never link Cyclone or a graspd library: that it works proves the contract is
# idl/*.idl. Its generated graspd.h / ros2.h have the names of Cyclone's generated headers, so they
# live in their own folders here and are on no other target's include path.

find_package(fastcdr QUIET)
find_package(fastrtps QUIET)
find_program(GRASPD_FASTDDSGEN fastddsgen)
set(_missing)
if(NOT fastrtps_FOUND)
  list(APPEND _missing "fastrtps (CMake package)")
endif()
if(NOT fastcdr_FOUND)
  list(APPEND _missing "fastcdr (CMake package)")
endif()
if(NOT GRASPD_FASTDDSGEN)
  list(APPEND _missing "fastddsgen (program)")
endif()
if(_missing)
  list(JOIN _missing ", " _missing)
  message(FATAL_ERROR
    "GRASPD_FASTDDS_CLIENT is ON but Fast DDS is missing: ${_missing}. Install the Debian packages "
    "libfastrtps-dev fastddsgen default-jre-headless (deploy/install-deps.sh does), or configure with "
    "-DGRASPD_FASTDDS_CLIENT=OFF.")
endif()

# One fastddsgen run per IDL file, each into its own folder.
set(_types_sources)
set(_types_dirs)
foreach(_idl graspd ros2)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/idl/${_idl})
  set(_files ${_out}/${_idl}.cxx ${_out}/${_idl}.h ${_out}/${_idl}PubSubTypes.cxx ${_out}/${_idl}PubSubTypes.h)
  add_custom_command(
    OUTPUT ${_files}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_out}
    COMMAND ${GRASPD_FASTDDSGEN} -replace -d ${_out} ${GRASPD_SOURCE_DIR}/idl/${_idl}.idl
    DEPENDS ${GRASPD_SOURCE_DIR}/idl/${_idl}.idl
    COMMENT "fastddsgen idl/${_idl}.idl"
    VERBATIM)
  list(APPEND _types_sources ${_out}/${_idl}.cxx ${_out}/${_idl}PubSubTypes.cxx)
  list(APPEND _types_dirs ${_out})
endforeach()

# The generated code, compiled without graspd's warning flags (it is not ours); SYSTEM includes
# keep its headers' warnings out of our -Werror build too.
add_library(graspd_fastdds_types OBJECT ${_types_sources})
target_include_directories(graspd_fastdds_types SYSTEM PUBLIC ${_types_dirs})
target_link_libraries(graspd_fastdds_types PUBLIC fastrtps fastcdr)

add_executable(graspd-fastdds-client
  main.cpp
  src/camera_files.cpp
  src/participant.cpp
  src/native_request.cpp
  src/ros2_camera.cpp
  src/shutdown.cpp)
target_include_directories(graspd-fastdds-client PRIVATE src)
target_compile_definitions(graspd-fastdds-client PRIVATE GRASPD_VERSION="${PROJECT_VERSION}")
target_link_libraries(graspd-fastdds-client PRIVATE
  graspd_fastdds_types opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json CLI11::CLI11 spdlog::spdlog
  tl::expected graspd_warnings)
if(GRASPD_SANITIZE)
  target_sources(graspd-fastdds-client PRIVATE src/asan_options.cpp)
endif()
