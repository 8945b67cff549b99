# sim: procedural and file-based objects and scenes, the Embree depth camera and its noise model,
# physics grasp trials (Simbody, FCL pre-checks), mesh files (assimp) and their URDF masses
# (urdfdom); all private to graspd_sim.
find_package(embree 3 REQUIRED)
find_package(Simbody REQUIRED)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)

add_library(graspd_sim STATIC
  src/arm_executor.cpp
  src/clearance.cpp
  src/depth_camera.cpp
  src/depth_noise.cpp
  src/head_views.cpp
  src/episode.cpp
  src/furniture.cpp
  src/grasp_trial.cpp
  src/internal/trial_simulation.cpp
  src/internal/finger_contact.cpp
  src/internal/free_state_integrator.cpp
  src/internal/gripper_shapes.cpp
  src/internal/physics_geometry.cpp
  src/internal/ply_reader.cpp
  src/mesh.cpp
  src/mesh_io.cpp
  src/objects.cpp
  src/settle.cpp
  src/tabletop.cpp)
target_include_directories(graspd_sim PUBLIC include PRIVATE src)
target_link_libraries(graspd_sim
  PUBLIC graspd_core graspd_config graspd_kinematics opencv_core
  PRIVATE embree opencv_imgproc OpenMP::OpenMP_CXX graspd_warnings ${Simbody_LIBRARIES} fcl
          assimp::assimp urdfdom::urdfdom_model)
# Simbody's headers warn under -Wall -Wextra -Wpedantic -Wshadow: include them as system headers.
target_include_directories(graspd_sim SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
# Debian builds Simbody without NDEBUG, and its State internals change layout with NDEBUG
# (StateImpl.h: CacheEntryInfo's debug-only members). An inline Simbody function compiled with
# NDEBUG in one of our sources and exported from an executable replaces the library's own copy
# at load time (one definition per symbol), and the library then walks its cache entries with the
# wrong size: realizeTopology() crashed. Sources that include Simbody's headers compile as the
# library was compiled. (tests/CMakeLists.txt does the same for the tests that include them.)
set_source_files_properties(src/arm_executor.cpp src/grasp_trial.cpp src/settle.cpp src/internal/finger_contact.cpp
                            src/internal/trial_simulation.cpp
                            src/internal/free_state_integrator.cpp src/internal/physics_geometry.cpp
                            PROPERTIES COMPILE_OPTIONS -UNDEBUG)
