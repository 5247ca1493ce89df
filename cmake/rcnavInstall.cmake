# Installed package: find_package(rcnav CONFIG) then target_link_libraries(app rcnav::engine).
include(CMakePackageConfigHelpers)
install(EXPORT rcnavTargets NAMESPACE rcnav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rcnav)
configure_package_config_file(cmake/rcnavConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/rcnavConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rcnav)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rcnavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rcnavConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/rcnavConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rcnav)
