# Install rules: `cmake --install build/release --prefix DIR` gives
#   include/pwmesh/...            the loader's and the converter's public headers
#   lib/libpwmesh_loader.a, lib/libpwmesh_converter.a
#   lib/cmake/pwmesh/             find_package(pwmesh) -> pwmesh::loader, pwmesh::converter
#   lib/pkgconfig/pwmesh-loader.pc
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PWMESH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pwmesh)
set(PWMESH_PKGCONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

install(TARGETS pwmesh_loader pwmesh_converter EXPORT pwmeshTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/loader/include/ ${PROJECT_SOURCE_DIR}/converter/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT pwmeshTargets NAMESPACE pwmesh:: DESTINATION ${PWMESH_CMAKE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/pwmeshConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pwmeshConfig.cmake INSTALL_DESTINATION ${PWMESH_CMAKE_DIR})
# 0.x: minor versions may break the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pwmeshConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pwmeshConfig.cmake ${PROJECT_BINARY_DIR}/pwmeshConfigVersion.cmake
  DESTINATION ${PWMESH_CMAKE_DIR})

# The .pc file finds the prefix relative to itself, so that the install can move.
file(RELATIVE_PATH PWMESH_PC_TO_PREFIX /prefix/${PWMESH_PKGCONFIG_DIR} /prefix)
configure_file(${PROJECT_SOURCE_DIR}/cmake/pwmesh-loader.pc.in ${PROJECT_BINARY_DIR}/pwmesh-loader.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/pwmesh-loader.pc DESTINATION ${PWMESH_PKGCONFIG_DIR})
