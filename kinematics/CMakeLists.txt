# graspd_kinematics: robot descriptions (URDF through urdfdom, the YAML beside it), forward
# kinematics and IK of a serial chain. No DDS: the planner and the simulation both use it.
find_package(urdfdom REQUIRED)
find_package(fcl REQUIRED)
add_library(graspd_kinematics STATIC src/chain.cpp src/ik.cpp src/robot.cpp src/robot_geometry.cpp src/trajectory.cpp)
target_include_directories(graspd_kinematics PUBLIC include)
target_link_libraries(graspd_kinematics
  PUBLIC Eigen3::Eigen tl::expected
  PRIVATE graspd_core urdfdom::urdfdom_model yaml-cpp spdlog::spdlog fcl graspd_warnings)
graspd_assert_no_dds(graspd_kinematics)

add_executable(graspd-robot main.cpp)
target_link_libraries(graspd-robot PRIVATE graspd_kinematics graspd_core graspd_warnings)
