# `cpack -G DEB` in a build folder configured for the /usr prefix (the release preset): the graspd
# .deb (docs/deploy.md). What it installs is cmake/install.cmake; the dependencies are the Debian
# packages of the libraries the executables link (dpkg-shlibdeps), the maintainer scripts and the
# conffiles are in deploy/debian/.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME graspd)
set(CPACK_PACKAGE_VENDOR "graspd developers")
set(CPACK_PACKAGE_CONTACT "graspd developers <graspd@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "6-DoF grasp planning service over DDS (GP-net+)")
set(CPACK_PACKAGE_DESCRIPTION
    "graspd answers depth frames published over DDS (Eclipse Cyclone DDS) with ranked, collision-checked \
parallel-jaw grasps in the robot's base frame, from any camera viewpoint, on a CPU. It runs as a daemon \
(graspd.service) with perception, inference and planner workers; graspctl is its command-line client and \
graspd-mockrobot a simulated robot for demonstrations.")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_SOURCE_DIR}/deploy/debian/postinst ${CMAKE_SOURCE_DIR}/deploy/debian/prerm
    ${CMAKE_SOURCE_DIR}/deploy/debian/postrm ${CMAKE_SOURCE_DIR}/deploy/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
