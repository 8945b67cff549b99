# config: the whole configuration (graspd/config/config.hpp): the sections of every component,
# load_config (the YAML file over the defaults, validated), the start-up log line and the DDS XML.
# The sections themselves live beside their components (graspd_<component>_config).
add_library(graspd_config STATIC src/config.cpp)
target_include_directories(graspd_config PUBLIC include PRIVATE ${PROJECT_BINARY_DIR}/common/gen)
target_link_libraries(graspd_config
  PUBLIC graspd_core graspd_perception_config graspd_inference_config graspd_planner_config
         graspd_service_config graspd_ros2_config
  PRIVATE yaml-cpp graspd_warnings)
graspd_assert_no_dds(graspd_config)
