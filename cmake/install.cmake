# `cmake --install`: graspd in the FHS layout (docs/deploy.md).
#   <prefix>/bin            the daemon, its workers (beside it: graspd starts them from there, and a
#                           worker on another host is started by hand or by its own unit), the tools
#   <prefix>/share/graspd   the model and its card, the robot descriptions, the Cyclone profiles
#                           (graspd/common/paths.hpp finds them relative to <prefix>/bin)
#   /etc/graspd             graspd.yaml (every key at its default) and cyclonedds.xml, for the
#                           administrator to edit (/etc for the /usr prefix, <prefix>/etc otherwise)
set(GRASPD_INSTALLED_PROGRAMS
  graspd graspd-perception graspd-inference graspd-planner
  graspctl graspd-mockrobot graspd-bench graspd-robot graspd-sim)
foreach(program IN LISTS GRASPD_INSTALLED_PROGRAMS)
  if(NOT TARGET ${program})
    message(FATAL_ERROR "install: no target ${program}")
  endif()
endforeach()
# Built with the tests (tests/support): renders the named test scenes a new user tries first.
if(TARGET graspd-testscene)
  list(APPEND GRASPD_INSTALLED_PROGRAMS graspd-testscene)
endif()
install(TARGETS ${GRASPD_INSTALLED_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(GRASPD_INSTALL_DATA ${CMAKE_INSTALL_DATADIR}/graspd)
install(FILES models/gpnet.onnx models/gpnet_far.onnx models/gpnet.md DESTINATION ${GRASPD_INSTALL_DATA}/models)
install(DIRECTORY models/robots DESTINATION ${GRASPD_INSTALL_DATA}/models)
install(FILES deploy/cyclonedds.xml deploy/cyclonedds-unicast.xml deploy/cyclonedds-multicast.xml deploy/graspd.yaml
        DESTINATION ${GRASPD_INSTALL_DATA}/deploy)
install(FILES deploy/secure/cyclonedds-secure.xml DESTINATION ${GRASPD_INSTALL_DATA}/deploy/secure)
install(PROGRAMS deploy/secure/make-credentials.sh DESTINATION ${GRASPD_INSTALL_DATA}/deploy/secure)

install(FILES deploy/graspd.yaml deploy/cyclonedds.xml DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/graspd)
install(FILES deploy/debian/default-graspd DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/default RENAME graspd)

# systemd units (the .deb enables graspd.service where systemd runs; docs/deploy.md).
install(FILES deploy/systemd/graspd.service deploy/systemd/graspd-mockrobot.service
              deploy/systemd/graspd-worker@.service
        DESTINATION lib/systemd/system)
install(FILES README.md docs/deploy.md docs/dds.md docs/security.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
