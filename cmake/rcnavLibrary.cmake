# rcnav_add_library(<layer> DEPENDS <targets...>): one library per layer, sources globbed from
# <layer>/src, public headers in <layer>/include/rcnav/<layer>. Exported as rcnav::<layer>, in
# its own export set (rcnav-<layer>-targets.cmake) so that find_package(rcnav COMPONENTS ...)
# loads, and finds the dependencies of, only the layers asked for. Static or shared after
# BUILD_SHARED_LIBS.
function(rcnav_add_library layer)
  cmake_parse_arguments(ARG "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(rcnav_${layer} ${sources})
  add_library(rcnav::${layer} ALIAS rcnav_${layer})
  set_target_properties(rcnav_${layer} PROPERTIES EXPORT_NAME ${layer} OUTPUT_NAME rcnav_${layer}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    DEFINE_SYMBOL ""  # no <target>_EXPORTS define: shared and static objects compile alike
    INSTALL_RPATH "$ORIGIN")  # an installed shared layer finds the layers below it beside it
  target_include_directories(rcnav_${layer} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(rcnav_${layer} PUBLIC cxx_std_20)
  target_link_libraries(rcnav_${layer} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE $<BUILD_INTERFACE:rcnav_flags> ${ARG_PRIVATE_DEPS})
  install(TARGETS rcnav_${layer} EXPORT rcnav-${layer}-targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT rcnav-${layer}-targets NAMESPACE rcnav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rcnav)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set_property(GLOBAL APPEND PROPERTY RCNAV_LAYERS ${layer})
endfunction()
