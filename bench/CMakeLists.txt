find_package(benchmark REQUIRED)
if(GRASPD_BUILD_TESTS)
  add_executable(bench_proposer bench_proposer.cpp)
  target_link_libraries(bench_proposer PRIVATE graspd_inference graspd_perception graspd_planner graspd_testing
                        benchmark::benchmark graspd_octomap graspd_warnings)
endif()

add_executable(graspd-bench graspd_bench.cpp)
target_link_libraries(graspd-bench PRIVATE graspd_client graspd_warnings)
