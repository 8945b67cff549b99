find_package(benchmark REQUIRED)
if(GRASPD_BUILD_TESTS)
  add_executable(bench_algorithms bench_algorithms.cpp)
  target_link_libraries(bench_algorithms PRIVATE graspd_inference graspd_perception graspd_planner graspd_sim graspd_testing
                        benchmark::benchmark graspd_octomap graspd_warnings)
endif()

add_executable(graspd-bench graspd_bench.cpp)
target_link_libraries(graspd-bench PRIVATE graspd_client graspd_warnings)
