# Test support: an exact ray caster for test frames and the named scenes.
add_library(graspd_testing STATIC src/raycast.cpp src/scenes.cpp)
target_include_directories(graspd_testing PUBLIC include)
target_link_libraries(graspd_testing PUBLIC graspd_formats graspd_config graspd_core opencv_core PRIVATE graspd_sim graspd_warnings)

add_executable(graspd-testscene make_scene.cpp)
target_link_libraries(graspd-testscene PRIVATE graspd_testing graspd_client opencv_imgcodecs graspd_warnings)
