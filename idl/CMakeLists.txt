# Generated C99 code, compiled once into a static library: graspd's own types (graspd.idl) and the
# ROS 2 message types graspd speaks on rt/ topics (ros2.idl).
idlc_generate(TARGET graspd_idl_gen FILES graspd.idl ros2.idl WARNINGS no-implicit-extensibility)

set(_generated ${CMAKE_CURRENT_BINARY_DIR}/graspd.c ${CMAKE_CURRENT_BINARY_DIR}/ros2.c)
add_library(graspd_idl STATIC ${_generated})
add_dependencies(graspd_idl graspd_idl_gen_generate)
set_source_files_properties(${_generated} PROPERTIES GENERATED TRUE)
target_include_directories(graspd_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(graspd_idl PUBLIC CycloneDDS::ddsc)
set_target_properties(graspd_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
