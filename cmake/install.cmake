# The installed library (issue 17): `cmake --install build --prefix P` puts
#   P/include/gaitspace/...            the public headers only (each target's FILE_SET HEADERS,
#                                      gaitspace_public_headers in CMakeLists.txt) and the
#                                      umbrella gaitspace/gaitspace.h
#   P/lib/libgaitspace_*.a             the libraries but render (EGL: the tool's own)
#   P/lib/cmake/gaitspace/             the CMake package: find_package(gaitspace CONFIG)
#   P/lib/pkgconfig/gaitspace.pc       pkg-config --cflags --libs gaitspace
#   P/bin/gaitspace                    the command-line tool
# tests/install builds and runs an out-of-tree program against the installed tree both ways.
include(CMakePackageConfigHelpers)

# Everything, with the umbrella header: gaitspace::gaitspace.
add_library(gaitspace_api INTERFACE)
target_sources(gaitspace_api INTERFACE FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/src
  FILES ${PROJECT_SOURCE_DIR}/src/gaitspace/gaitspace.h)
target_link_libraries(gaitspace_api INTERFACE gaitspace_experiments)
set_target_properties(gaitspace_api PROPERTIES EXPORT_NAME gaitspace)

# The floors under src/gaitspace/ install as gaitspace/<floor>/; the top-level controllers/ and
# experiments/ (DESIGN §1) under gaitspace/ too, with that folder on their include path.
install(TARGETS gaitspace_base gaitspace_motion gaitspace_gait_runtime gaitspace_gait gaitspace_physics gaitspace_api
  EXPORT gaitspaceTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS gaitspace_controllers gaitspace_experiments
  EXPORT gaitspaceTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gaitspace)
install(EXPORT gaitspaceTargets NAMESPACE gaitspace:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gaitspace)

configure_package_config_file(cmake/gaitspaceConfig.cmake.in ${PROJECT_BINARY_DIR}/gaitspaceConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gaitspace)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gaitspaceConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gaitspaceConfig.cmake ${PROJECT_BINARY_DIR}/gaitspaceConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gaitspace)

# pkg-config: a relocatable prefix (relative to the .pc file's own folder).
file(RELATIVE_PATH GAITSPACE_PC_UP /root/${CMAKE_INSTALL_LIBDIR}/pkgconfig /root)
string(REGEX REPLACE "/$" "" GAITSPACE_PC_UP "${GAITSPACE_PC_UP}")
configure_file(cmake/gaitspace.pc.in ${PROJECT_BINARY_DIR}/gaitspace.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/gaitspace.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

install(TARGETS gaitspace RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
