# Install rules: libpenumbra.a, the public headers (engine/include/penumbra) and a CMake
# package, so that a host application builds against an install prefix with
#   find_package(Penumbra REQUIRED)
#   target_link_libraries(app PRIVATE Penumbra::penumbra)
# Nothing else is installed: not penumbra_internal, the tests or the samples.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PENUMBRA_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Penumbra)

install(TARGETS penumbra
  EXPORT PenumbraTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/include/penumbra
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(EXPORT PenumbraTargets
  NAMESPACE Penumbra::
  DESTINATION ${PENUMBRA_CMAKE_INSTALL_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/PenumbraConfig.cmake.in
  ${PROJECT_BINARY_DIR}/PenumbraConfig.cmake
  INSTALL_DESTINATION ${PENUMBRA_CMAKE_INSTALL_DIR})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/PenumbraConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/PenumbraConfig.cmake ${PROJECT_BINARY_DIR}/PenumbraConfigVersion.cmake
  DESTINATION ${PENUMBRA_CMAKE_INSTALL_DIR})
