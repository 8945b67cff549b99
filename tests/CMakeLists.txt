find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(support)

# One executable per component keeps link times low; ctest sees every TEST separately.
function(graspd_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE graspd_testing GTest::gtest_main graspd_warnings ${GRASPD_TEST_LIBS})
  gtest_discover_tests(${name} TEST_PREFIX "${GRASPD_TEST_PREFIX}" DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

set(GRASPD_TEST_LIBS graspd_dds)
graspd_unit_test(test_common unit/common/test_geometry.cpp unit/common/test_gripper.cpp
                 unit/common/test_paths.cpp
                 unit/common/test_log_limiter.cpp
                 unit/common/test_latency.cpp
                 unit/common/test_worker_link.cpp
                 unit/common/test_cyclone_profiles.cpp
                 unit/common/test_service_partition.cpp
                 unit/common/test_dds_senders.cpp
                 unit/common/test_wire_versions.cpp
                 unit/common/test_sight_lines.cpp)
target_compile_definitions(test_common PRIVATE GRASPD_SOURCE_DIR="${GRASPD_SOURCE_DIR}")
set(GRASPD_TEST_LIBS graspd_config)
graspd_unit_test(test_config unit/config/test_config.cpp)
target_compile_definitions(test_config PRIVATE GRASPD_SOURCE_DIR="${GRASPD_SOURCE_DIR}")
set(GRASPD_TEST_LIBS graspd_kinematics graspd_core)
graspd_unit_test(test_kinematics unit/kinematics/test_kinematics.cpp)
set(GRASPD_TEST_LIBS graspd_perception graspd_octomap)
graspd_unit_test(test_perception unit/perception/test_validation.cpp unit/perception/test_averager.cpp
                 unit/perception/test_collision_map.cpp)
# graspd-train's ONNX writer (no torch) makes the test models of the gpnet proposer.
set(GRASPD_TEST_LIBS graspd_inference graspd_train_core onnx_proto)
graspd_unit_test(test_inference unit/inference/test_nms.cpp unit/inference/test_analytic_proposer.cpp
                 unit/inference/test_gpnet_proposer.cpp unit/inference/test_refinement.cpp)
set(GRASPD_TEST_LIBS graspd_planner graspd_perception graspd_inference)
graspd_unit_test(test_planner unit/planner/test_grasp_checker.cpp unit/planner/test_arm_collision.cpp
  unit/planner/test_arm_planner.cpp unit/planner/test_scene_map.cpp unit/planner/test_self_filter.cpp)
set(GRASPD_TEST_LIBS graspd_supervision)
graspd_unit_test(test_service unit/service/test_request_tracker.cpp unit/service/test_child_process.cpp
                 unit/service/test_frame_queue.cpp unit/service/test_supervisor.cpp unit/service/test_dispatcher.cpp
                 unit/service/test_status.cpp)
set(GRASPD_TEST_LIBS graspd_ros2)
set(GRASPD_TEST_PREFIX "ros2.")  # `ctest -R ros2` selects every test of the ROS 2 path
graspd_unit_test(test_ros2 unit/ros2/test_transform_buffer.cpp unit/ros2/test_frames.cpp unit/ros2/test_ros2_msgs.cpp)
target_compile_definitions(test_ros2 PRIVATE GRASPD_SOURCE_DIR="${GRASPD_SOURCE_DIR}")
set(GRASPD_TEST_PREFIX "")
set(GRASPD_TEST_LIBS graspd_formats)
graspd_unit_test(test_formats unit/formats/test_files.cpp)
set(GRASPD_TEST_LIBS graspd_fuzz_harnesses)
graspd_unit_test(test_fuzz_inputs unit/fuzz/test_fuzz_inputs.cpp)
target_compile_definitions(test_fuzz_inputs PRIVATE GRASPD_SOURCE_DIR="${GRASPD_SOURCE_DIR}")

set(GRASPD_TEST_LIBS graspd_sim)
graspd_unit_test(test_sim unit/sim/test_sim.cpp unit/sim/test_grasp_trial.cpp unit/sim/test_settle.cpp
                 unit/sim/test_scenes.cpp unit/sim/test_mesh.cpp unit/sim/test_mesh_io.cpp unit/sim/test_objects.cpp
                 unit/sim/test_shape_trials.cpp unit/sim/test_finger_contact.cpp
                 unit/sim/test_free_state_integrator.cpp)
# test_finger_contact.cpp and test_free_state_integrator.cpp check graspd_sim's private finger contact force
# and trial integrator on Simbody systems of their own.
find_package(Simbody REQUIRED)
target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
target_include_directories(test_sim SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(test_sim PRIVATE ${Simbody_LIBRARIES})
# Compiled without NDEBUG as Debian's Simbody is (why: sim/CMakeLists.txt).
set_source_files_properties(unit/sim/test_finger_contact.cpp unit/sim/test_free_state_integrator.cpp
                            PROPERTIES COMPILE_OPTIONS -UNDEBUG)

set(GRASPD_TEST_LIBS graspd_datagen)
graspd_unit_test(test_datagen unit/datagen/test_antipodal.cpp unit/datagen/test_hinge.cpp
                 unit/datagen/test_scene_labels.cpp unit/datagen/test_dataset.cpp)
target_link_libraries(test_datagen PRIVATE opencv_imgcodecs)

# The trainer: libtorch, only here and in graspd-train.
set(GRASPD_TEST_LIBS graspd_train_torch graspd_datagen opencv_dnn)
add_executable(test_train unit/train/test_train.cpp)
target_link_libraries(test_train PRIVATE graspd_testing GTest::gtest_main graspd_warnings ${GRASPD_TEST_LIBS})
# libtorch trains 5x slower with glibc's malloc (docs/architecture.md): as graspd-train does, under jemalloc.
gtest_discover_tests(test_train DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit ENVIRONMENT
                     "LD_PRELOAD=/usr/lib/x86_64-linux-gnu/libjemalloc.so.2;MALLOC_CONF=dirty_decay_ms:-1,muzzy_decay_ms:-1")

set(GRASPD_TEST_LIBS graspd_bench graspd_kinematics graspd_sim)
graspd_unit_test(test_bench unit/bench/test_protocol.cpp unit/bench/test_pipeline.cpp unit/bench/test_ik_benchmark.cpp
                 unit/bench/test_arm_benchmark.cpp unit/bench/test_arm_execution.cpp)

# One pipeline, no DDS in the algorithms (docs/architecture.md): the libraries are checked at configure time
# (graspd_assert_no_dds); this checks the linked result — the algorithm tests and the in-process
# benchmark's tests are executables without Cyclone.
add_test(NAME BuildGraph.AlgorithmTestsLinkNoDds
         COMMAND sh -c "for t in \"$@\"; do if ldd \"$t\" | grep -q libddsc; then echo \"$t links Cyclone DDS\"; exit 1; fi; done; echo \"$# executables without Cyclone DDS\""
                 sh $<TARGET_FILE:test_perception> $<TARGET_FILE:test_inference> $<TARGET_FILE:test_planner>
                    $<TARGET_FILE:test_sim> $<TARGET_FILE:test_datagen> $<TARGET_FILE:test_bench>
                    $<TARGET_FILE:test_service> $<TARGET_FILE:test_formats>
                    $<TARGET_FILE:test_config>)
set_tests_properties(BuildGraph.AlgorithmTestsLinkNoDds PROPERTIES LABELS unit)

add_subdirectory(integration)
add_subdirectory(wire)
