cmake_minimum_required(VERSION 3.22)
# Cyclone's idlc emits C99; the rest of graspd is C++17.
project(graspd VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(GRASPD_WERROR "Treat warnings in graspd's own code as errors" ON)
option(GRASPD_SANITIZE "Build with AddressSanitizer + LeakSanitizer" OFF)
option(GRASPD_BUILD_TESTS "Build the test suite" ON)
option(GRASPD_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang; the fuzz preset, scripts/fuzz.sh)" OFF)
option(GRASPD_FASTDDS_CLIENT "Build graspd-fastdds-client, a client on Fast DDS that shares only the IDL" ON)

if(GRASPD_SANITIZE)
  add_compile_options(-fsanitize=address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()

# Fuzzing: every library the harnesses reach is instrumented for libFuzzer's coverage and built
# with ASan and UBSan (any undefined behaviour aborts); the harnesses link libFuzzer's main.
if(GRASPD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRASPD_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warning flags apply to graspd's targets only (never to generated or third-party code).
add_library(graspd_warnings INTERFACE)
target_compile_options(graspd_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<BOOL:${GRASPD_WERROR}>>:-Werror>)

find_package(CycloneDDS REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d dnn)
find_package(octomap REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tl-expected REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
# ONNX's protobuf classes: the trainer writes GP-net+ models, the inference process reads their
# metadata (it runs them with OpenCV DNN). libtorch only for the trainer (train/).
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)
find_package(Torch REQUIRED)

# octomap ships variables, not targets: wrap them once.
add_library(graspd_octomap INTERFACE)
target_include_directories(graspd_octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(graspd_octomap INTERFACE ${OCTOMAP_LIBRARIES})

# The algorithm libraries (and the in-process benchmark) must build without DDS (docs/architecture.md,
# "Components and their dependency order"): fail the configuration when one of them links the DDS layer.
function(graspd_assert_no_dds target)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue t)
    if(t IN_LIST seen OR NOT TARGET ${t})
      continue()
    endif()
    list(APPEND seen ${t})
    if(t MATCHES "^(graspd_dds|graspd_idl|CycloneDDS::ddsc|graspd_client)$")
      message(FATAL_ERROR "${target} links ${t}: the algorithms must not depend on DDS")
    endif()
    get_target_property(libs ${t} LINK_LIBRARIES)
    get_target_property(ilibs ${t} INTERFACE_LINK_LIBRARIES)
    foreach(l IN LISTS libs ilibs)
      if(l AND NOT l MATCHES "-NOTFOUND$")
        string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" l "${l}")
        list(APPEND queue ${l})
      endif()
    endforeach()
  endwhile()
endfunction()

# A component's section of the configuration (<component>/include/graspd/<component>/config.hpp,
# src/config.cpp): its own small library, so that graspd_config (the whole) needs no component's
# algorithms, and each component links only its own section.
function(graspd_config_section target)
  add_library(${target} STATIC src/config.cpp)
  target_include_directories(${target} PUBLIC include)
  target_link_libraries(${target} PUBLIC graspd_core PRIVATE yaml-cpp graspd_warnings)
  graspd_assert_no_dds(${target})
endfunction()

# FHS install directories (bin, share, /etc for the /usr prefix): docs/deploy.md.
include(GNUInstallDirs)

# Where executables land, so that graspd finds its workers beside itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(GRASPD_SOURCE_DIR ${CMAKE_SOURCE_DIR})

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(formats)
add_subdirectory(kinematics)
add_subdirectory(perception)
add_subdirectory(inference)
add_subdirectory(planner)
add_subdirectory(ros2)
add_subdirectory(service)
add_subdirectory(config)
add_subdirectory(client)
add_subdirectory(sim)
add_subdirectory(mockrobot)
add_subdirectory(datagen)
add_subdirectory(train)
add_subdirectory(bench)

add_subdirectory(fuzz)

if(GRASPD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/install.cmake)
include(cmake/package.cmake)
