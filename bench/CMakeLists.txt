find_package(benchmark REQUIRED)
if(GRASPD_BUILD_TESTS)
  add_executable(bench_algorithms bench_algorithms.cpp)
  target_link_libraries(bench_algorithms PRIVATE graspd_inference graspd_perception graspd_planner graspd_sim graspd_testing
                        benchmark::benchmark graspd_octomap graspd_warnings)
endif()

# The protocols: in-process (the service's libraries plus the simulation) and live (graspd and
# graspd-mockrobot --serve over DDS).
add_library(graspd_bench STATIC src/protocol.cpp src/live.cpp)
target_include_directories(graspd_bench PUBLIC include)
target_link_libraries(graspd_bench
  PUBLIC graspd_common nlohmann_json::nlohmann_json
  PRIVATE graspd_client graspd_inference graspd_perception graspd_planner graspd_sim graspd_octomap opencv_imgproc
          opencv_imgcodecs graspd_warnings)

add_executable(graspd-bench graspd_bench.cpp)
target_link_libraries(graspd-bench PRIVATE graspd_bench graspd_client graspd_service graspd_sim opencv_imgcodecs yaml-cpp
                      graspd_warnings)
