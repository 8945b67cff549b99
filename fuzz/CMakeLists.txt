# Fuzz harnesses (docs/fuzzing.md): one function per place outside bytes enter graspd. They are a
# library in every build, so that the test suite runs the seed corpora and the regression inputs
# through them; with GRASPD_FUZZ (the fuzz preset, clang) each also becomes a libFuzzer executable
# graspd-fuzz-<name>, which scripts/fuzz.sh runs.
set(GRASPD_FUZZ_HARNESSES depth_frame ros2_frame config camera_json depth_image mesh ply object_urdf)

set(_sources)
foreach(h IN LISTS GRASPD_FUZZ_HARNESSES)
  list(APPEND _sources ${h}.cpp)
endforeach()
add_library(graspd_fuzz_harnesses STATIC ${_sources})
target_include_directories(graspd_fuzz_harnesses PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspd_fuzz_harnesses
  PUBLIC graspd_perception_node graspd_ros2 graspd_formats graspd_sim graspd_core
  PRIVATE graspd_warnings)

# Writes the seed corpora of fuzz/corpus/ (committed; rerun when an input format changes).
add_executable(graspd-fuzz-seeds make_seeds.cpp)
target_link_libraries(graspd-fuzz-seeds PRIVATE graspd_fuzz_harnesses CLI11::CLI11 opencv_imgcodecs graspd_warnings)

if(GRASPD_FUZZ)
  add_custom_target(graspd_fuzzers)
  foreach(h IN LISTS GRASPD_FUZZ_HARNESSES)
    add_executable(graspd-fuzz-${h} entry.cpp)
    target_compile_definitions(graspd-fuzz-${h} PRIVATE GRASPD_FUZZ_ENTRY=graspd_fuzz_${h})
    target_link_libraries(graspd-fuzz-${h} PRIVATE graspd_fuzz_harnesses)
    target_link_options(graspd-fuzz-${h} PRIVATE -fsanitize=fuzzer)
    add_dependencies(graspd_fuzzers graspd-fuzz-${h})
  endforeach()
  add_dependencies(graspd_fuzzers graspd-fuzz-seeds)
endif()
