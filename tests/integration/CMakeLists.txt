# Multi-process tests: the real daemon and workers on a private DDS domain per test.
add_executable(test_integration test_service.cpp test_graspctl.cpp test_benchmark.cpp test_ros2.cpp test_datagen.cpp
               test_reliability.cpp test_security.cpp test_install.cpp test_workers.cpp)
target_link_libraries(test_integration PRIVATE graspd_testing graspd_service graspd_client graspd_bench graspd_bench_load
                      graspd_sim GTest::gtest_main
                      opencv_imgcodecs opencv_imgproc graspd_warnings)
target_compile_definitions(test_integration PRIVATE GRASPD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                           GRASPD_SOURCE_DIR="${GRASPD_SOURCE_DIR}"
                           # test_install.cpp: `cmake --install` of this build, and where it puts things
                           GRASPD_CMAKE_COMMAND="${CMAKE_COMMAND}" GRASPD_BUILD_DIR="${CMAKE_BINARY_DIR}"
                           GRASPD_INSTALL_FULL_BINDIR="${CMAKE_INSTALL_FULL_BINDIR}"
                           GRASPD_INSTALL_FULL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}"
                           GRASPD_INSTALL_FULL_SYSCONFDIR="${CMAKE_INSTALL_FULL_SYSCONFDIR}")
add_dependencies(test_integration graspd graspd-perception graspd-inference graspd-planner graspctl graspd-testscene graspd-mockrobot
                 graspd-bench graspd-datagen
                 graspd-robot graspd-sim)  # installed by test_install.cpp with the rest
# Tests of the ROS 2 path and of the Fast DDS client are named ros2.<suite>.<test> and
# fastdds.<suite>.<test>, so that `ctest -R 'ros2|fastdds'` selects them (ctest -R is case-sensitive).
gtest_discover_tests(test_integration TEST_FILTER "Ros2*" TEST_PREFIX "ros2." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration TIMEOUT 300)
if(GRASPD_FASTDDS_CLIENT)
  # Runs the Fast DDS client as a child process only: nothing of Fast DDS is linked here.
  target_sources(test_integration PRIVATE test_fastdds.cpp)
  add_dependencies(test_integration graspd-fastdds-client)
  gtest_discover_tests(test_integration TEST_FILTER "FastDds*" TEST_PREFIX "fastdds." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS integration TIMEOUT 300)
endif()
# The tests that load graspd as much as it serves (several clients streaming, or one in a closed
# loop) never run beside each other: two of them on the two cores starved the daemon's receive
# thread long enough (ASan, a fresh clone's ctest order) that a client's frame waited over the 1 s
# a reliable write may block. The overload tests (three cameras at 30 fps, 54 MB/s of frames) run
# alone: under ASan beside the closed-loop and graspctl tests, or beside a build, a client's write
# still timed out so now and then. The others still run beside the lighter tests.
set(graspd_load_tests "Overload*:Chaos*:Soak*:ServiceBenchmark*")
gtest_discover_tests(test_integration TEST_FILTER "Overload*" DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration TIMEOUT 300 RUN_SERIAL TRUE)
gtest_discover_tests(test_integration TEST_FILTER "Chaos*:Soak*:ServiceBenchmark*" DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration TIMEOUT 300 RESOURCE_LOCK graspd_load)
gtest_discover_tests(test_integration TEST_FILTER "-FastDds*:Ros2*:${graspd_load_tests}" DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration TIMEOUT 300)
