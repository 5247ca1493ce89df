# Installed package: find_package(rcnav CONFIG REQUIRED COMPONENTS kernels engine), then
# target_link_libraries(app PRIVATE rcnav::engine). One export set per layer
# (cmake/rcnavLibrary.cmake); the config loads the ones asked for and their dependencies.
include(CMakePackageConfigHelpers)
get_property(RCNAV_LAYERS GLOBAL PROPERTY RCNAV_LAYERS)
set(RCNAV_SHARED ${BUILD_SHARED_LIBS})
if(NOT RCNAV_SHARED)
  set(RCNAV_SHARED OFF)
endif()
configure_package_config_file(cmake/rcnavConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/rcnavConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rcnav)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rcnavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rcnavConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/rcnavConfigVersion.cmake
  cmake/modules/FindCHOLMOD.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rcnav)
