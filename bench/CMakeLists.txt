find_package(benchmark REQUIRED)
if(GRASPD_BUILD_TESTS)
  add_executable(bench_algorithms bench_algorithms.cpp)
  target_link_libraries(bench_algorithms PRIVATE graspd_bench graspd_datagen graspd_inference graspd_perception graspd_planner graspd_sim graspd_testing
                        benchmark::benchmark graspd_octomap opencv_dnn graspd_warnings)
endif()

# The protocols. graspd_bench: the in-process pipeline (the workers' stage code chained in one
# process) on the simulation, and the report; it builds without DDS. graspd_bench_live: the same
# protocols through graspd and graspd-mockrobot --serve over DDS.
add_library(graspd_bench STATIC src/pipeline.cpp src/protocol.cpp src/ik_benchmark.cpp src/arm_benchmark.cpp)
target_include_directories(graspd_bench PUBLIC include)
target_link_libraries(graspd_bench
  PUBLIC graspd_core graspd_config graspd_formats graspd_planner nlohmann_json::nlohmann_json tl::expected
  PRIVATE graspd_inference graspd_perception graspd_sim graspd_kinematics graspd_octomap opencv_imgproc
          opencv_imgcodecs graspd_warnings)
graspd_assert_no_dds(graspd_bench)

add_library(graspd_bench_live STATIC src/live.cpp)
target_link_libraries(graspd_bench_live
  PUBLIC graspd_bench
  PRIVATE graspd_client graspd_sim graspd_warnings)

# Load on a live graspd: streaming clients, and the overload and chaos runs built on them.
add_library(graspd_bench_load STATIC src/load.cpp src/chaos.cpp src/soak.cpp)
target_include_directories(graspd_bench_load PUBLIC include)
target_link_libraries(graspd_bench_load
  PUBLIC graspd_client nlohmann_json::nlohmann_json
  PRIVATE graspd_sim opencv_imgproc opencv_imgcodecs graspd_warnings)

add_executable(graspd-bench graspd_bench.cpp stress.cpp)
target_link_libraries(graspd-bench PRIVATE graspd_bench graspd_bench_live graspd_bench_load graspd_client graspd_service graspd_sim graspd_kinematics
                      opencv_imgcodecs yaml-cpp graspd_warnings)
