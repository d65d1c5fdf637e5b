# `cmake --install build --prefix P` installs the library, its headers, the CLI and a CMake package
# (koopctlConfig.cmake, its version file and the exported targets) so that a downstream project
# does find_package(koopctl 0.2 REQUIRED) and links koopctl::koopctl.
include(CMakePackageConfigHelpers)

set(KOOPCTL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/koopctl)
install(TARGETS koopctl EXPORT koopctlTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS koopctl_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/koopctl ${CMAKE_CURRENT_BINARY_DIR}/include/koopctl
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT koopctlTargets NAMESPACE koopctl:: DESTINATION ${KOOPCTL_CMAKE_DIR})

configure_package_config_file(cmake/koopctlConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/koopctlConfig.cmake INSTALL_DESTINATION ${KOOPCTL_CMAKE_DIR})
# 0.x releases break compatibility between minor versions.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/koopctlConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/koopctlConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/koopctlConfigVersion.cmake DESTINATION ${KOOPCTL_CMAKE_DIR})
