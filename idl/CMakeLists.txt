# Generated C99 code, compiled once into a static library.
idlc_generate(TARGET graspd_idl_gen FILES graspd.idl WARNINGS no-implicit-extensibility)

add_library(graspd_idl STATIC ${CMAKE_CURRENT_BINARY_DIR}/graspd.c)
add_dependencies(graspd_idl graspd_idl_gen_generate)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/graspd.c PROPERTIES GENERATED TRUE)
target_include_directories(graspd_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(graspd_idl PUBLIC CycloneDDS::ddsc)
set_target_properties(graspd_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
