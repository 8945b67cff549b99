# Multi-process tests: the real daemon and workers on a private DDS domain per test.
add_executable(test_integration test_service.cpp test_graspctl.cpp test_benchmark.cpp test_ros2.cpp)
target_link_libraries(test_integration PRIVATE graspd_testing graspd_service graspd_client graspd_sim GTest::gtest_main
                      opencv_imgcodecs opencv_imgproc graspd_warnings)
target_compile_definitions(test_integration PRIVATE GRASPD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                           GRASPD_SOURCE_DIR="${GRASPD_SOURCE_DIR}")
add_dependencies(test_integration graspd graspd-perception graspd-inference graspd-planner graspctl graspd-mockrobot
                 graspd-bench)
if(GRASPD_FASTDDS_CLIENT)
  # Runs the Fast DDS client as a child process only: nothing of Fast DDS is linked here.
  target_sources(test_integration PRIVATE test_fastdds.cpp)
  add_dependencies(test_integration graspd-fastdds-client)
  # Its tests are named fastdds.<suite>.<test>, so that `ctest -R fastdds` selects them.
  gtest_discover_tests(test_integration TEST_FILTER "FastDds*" TEST_PREFIX "fastdds." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS integration TIMEOUT 300)
  gtest_discover_tests(test_integration TEST_FILTER "-FastDds*" DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS integration TIMEOUT 300)
else()
  gtest_discover_tests(test_integration DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 300)
endif()
