# rcnav_add_library(<layer> DEPENDS <targets...>): one library per layer, sources globbed from
# <layer>/src, public headers in <layer>/include/rcnav/<layer>. Exported as rcnav::<layer>.
function(rcnav_add_library layer)
  cmake_parse_arguments(ARG "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(rcnav_${layer} ${sources})
  add_library(rcnav::${layer} ALIAS rcnav_${layer})
  set_target_properties(rcnav_${layer} PROPERTIES EXPORT_NAME ${layer} OUTPUT_NAME rcnav_${layer})
  target_include_directories(rcnav_${layer} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(rcnav_${layer} PUBLIC cxx_std_20)
  # Same Eigen alignment for rcnav and its users whatever -march they use (ABI safety).
  target_compile_definitions(rcnav_${layer} PUBLIC EIGEN_MAX_ALIGN_BYTES=64)
  target_link_libraries(rcnav_${layer} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE $<BUILD_INTERFACE:rcnav_flags> ${ARG_PRIVATE_DEPS})
  install(TARGETS rcnav_${layer} EXPORT rcnavTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
