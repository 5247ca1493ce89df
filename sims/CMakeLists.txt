# sims: worlds, robots, sensors, controllers, rollouts (SINAR 2D and e-puck on ODE).
include(${PROJECT_SOURCE_DIR}/cmake/rcnavLibrary.cmake)
file(GLOB_RECURSE _sims_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(_sims_sources)
  rcnav_add_library(sims
    PUBLIC_DEPS rcnav::kernels TBB::tbb
    PRIVATE_DEPS PkgConfig::ODE tomlplusplus::tomlplusplus fmt::fmt)
  # The thesis worlds (sims/worlds/*.toml), found by load_world(); RCNAV_WORLDS_DIR overrides.
  target_compile_definitions(rcnav_sims PRIVATE RCNAV_SIMS_WORLDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/worlds")
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rcnav/worlds FILES_MATCHING PATTERN "*.toml")
endif()
