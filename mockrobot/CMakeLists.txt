# The mock robot's executables over the sim library: graspd-mockrobot (the closed loop through
# graspd, and --serve: the simulated world of the live benchmark and the tests) and graspd-sim (a
# generated frame as files any client can send). sim/ is the physics and rendering only; these are
# its clients on DDS and on disk.
add_executable(graspd-sim graspd_sim.cpp)
target_link_libraries(graspd-sim PRIVATE graspd_sim graspd_formats opencv_imgcodecs graspd_warnings)

add_executable(graspd-mockrobot mockrobot.cpp mock_world.cpp)
target_link_libraries(graspd-mockrobot PRIVATE graspd_sim graspd_client graspd_octomap opencv_imgcodecs graspd_warnings)
