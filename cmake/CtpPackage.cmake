# The installed package. `cmake --install build/release [--prefix P]` puts under the prefix:
#   include/ctp/<layer>/*.h      the public headers (test-only ones left out: see ctp_export)
#   lib/libctp_<layer>.a         the libraries, as the targets ctp::<layer>
#   lib/cmake/ctp/               ctpConfig.cmake, its version file and the exported targets
#   bin/ctp                      the command-line tool
#   share/ctp/data/              the shipped intersection, scenario and sweep files
# A consumer calls find_package(ctp REQUIRED) and links ctp::planner (the left-turn planner and
# everything below it) or any ctp::<layer>; examples/cpp is one, built against an installed copy by
# the test Interop.CppExampleAgainstInstall.

include(CMakePackageConfigHelpers)
set(CTP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/ctp CACHE STRING "Where ctpConfig.cmake is installed (relative to the prefix)")

# ctp::planner: the name a planner user links; the left-turn planner (leftturn) with the scene,
# intersection, geometry and solver layers it stands on.
add_library(ctp_planner INTERFACE)
target_link_libraries(ctp_planner INTERFACE ctp_leftturn)
set_target_properties(ctp_planner PROPERTIES EXPORT_NAME planner)
add_library(ctp::planner ALIAS ctp_planner)
install(TARGETS ctp_planner EXPORT ctpTargets)

install(TARGETS ctp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ctp/data)

install(EXPORT ctpTargets NAMESPACE ctp:: DESTINATION ${CTP_INSTALL_CMAKEDIR} FILE ctpTargets.cmake)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ctpConfig.cmake.in ${PROJECT_BINARY_DIR}/ctpConfig.cmake
                              INSTALL_DESTINATION ${CTP_INSTALL_CMAKEDIR} PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_DATADIR)
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ctpConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ctpConfig.cmake ${PROJECT_BINARY_DIR}/ctpConfigVersion.cmake DESTINATION ${CTP_INSTALL_CMAKEDIR})
