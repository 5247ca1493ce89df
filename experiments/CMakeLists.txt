# experiments: one unit per thesis experiment ID, configs, and the rcnav command line.
include(${PROJECT_SOURCE_DIR}/cmake/rcnavLibrary.cmake)
set(_exp_deps rcnav::engine)
if(TARGET rcnav_sims)
  list(APPEND _exp_deps rcnav::sims)
endif()
# toml++ is private: Config keeps it out of its header. The public headers declare nlohmann's
# JSON type only (json_fwd.hpp); sources that use JSON values include json.hpp themselves.
rcnav_add_library(experiments PUBLIC_DEPS ${_exp_deps} nlohmann_json::nlohmann_json
  PRIVATE_DEPS tomlplusplus::tomlplusplus fmt::fmt TBB::tbb)
target_include_directories(rcnav_experiments PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# The default configs, compiled in so `rcnav run` works from any folder.
file(GLOB _configs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/configs/*.toml)
set(_embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_configs.cpp)
add_custom_command(OUTPUT ${_embedded}
  COMMAND ${CMAKE_COMMAND} -DCONFIG_DIR=${CMAKE_CURRENT_SOURCE_DIR}/configs -DOUTPUT=${_embedded}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_configs.cmake
  DEPENDS ${_configs} ${PROJECT_SOURCE_DIR}/cmake/embed_configs.cmake
  COMMENT "Embedding experiment configs")
target_sources(rcnav_experiments PRIVATE ${_embedded})

file(GLOB_RECURSE _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(rcnav ${_cli_sources})
target_include_directories(rcnav PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(rcnav PRIVATE rcnav::experiments CLI11::CLI11 fmt::fmt tomlplusplus::tomlplusplus rcnav_flags)
install(TARGETS rcnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
