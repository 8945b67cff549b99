# The wire as it was published: a client built from frozen copies of the v1 IDL and of the ROS 2
# message types (test_published_wire), and a client whose types do not match
# (test_wire_mismatched_reader). They link none of graspd's libraries: each has its own generated
# types, as a third-party client would, and runs graspd's executables as child processes.
idlc_generate(TARGET graspd_wire_published_gen FILES v1_published.idl ros2_published.idl
              WARNINGS no-implicit-extensibility)
set(_published ${CMAKE_CURRENT_BINARY_DIR}/v1_published.c ${CMAKE_CURRENT_BINARY_DIR}/ros2_published.c)
set_source_files_properties(${_published} PROPERTIES GENERATED TRUE)
add_library(graspd_wire_published STATIC ${_published})
add_dependencies(graspd_wire_published graspd_wire_published_gen_generate)
target_include_directories(graspd_wire_published PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(graspd_wire_published PUBLIC CycloneDDS::ddsc)

idlc_generate(TARGET graspd_wire_mismatched_gen FILES result_with_skipped.idl WARNINGS no-implicit-extensibility)
set(_mismatched ${CMAKE_CURRENT_BINARY_DIR}/result_with_skipped.c)
set_source_files_properties(${_mismatched} PROPERTIES GENERATED TRUE)
add_executable(test_wire_mismatched_reader mismatched_reader.cpp ${_mismatched})
add_dependencies(test_wire_mismatched_reader graspd_wire_mismatched_gen_generate)
target_include_directories(test_wire_mismatched_reader PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(test_wire_mismatched_reader PRIVATE CycloneDDS::ddsc graspd_warnings)

add_executable(test_published_wire test_published_wire.cpp)
target_link_libraries(test_published_wire PRIVATE graspd_wire_published GTest::gtest_main nlohmann_json::nlohmann_json
                      opencv_imgcodecs graspd_warnings)
target_compile_definitions(test_published_wire PRIVATE GRASPD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                           GRASPD_SOURCE_DIR="${GRASPD_SOURCE_DIR}")
add_dependencies(test_published_wire graspd graspd-perception graspd-inference graspd-planner graspd-testscene
                 test_wire_mismatched_reader)
# One ctest entry: its tests share one graspd (started once, on domain 190). Not labelled
# "integration": the sanitizer pass builds only test_integration.
add_test(NAME wire.PublishedTypes COMMAND test_published_wire)
set_tests_properties(wire.PublishedTypes PROPERTIES LABELS wire TIMEOUT 300)
