# kernels: pure numerics (reservoir steps, ridge, spectra, resampling, array I/O). No robots.
include(${PROJECT_SOURCE_DIR}/cmake/rcnavLibrary.cmake)
rcnav_add_library(kernels
  PUBLIC_DEPS Eigen3::Eigen OpenMP::OpenMP_CXX TBB::tbb
  PRIVATE_DEPS BLAS::BLAS CHOLMOD::CHOLMOD)
target_include_directories(rcnav_kernels PRIVATE ${SPECTRA_INCLUDE_DIR})
# Generated public headers: rcnav/version.hpp and rcnav/kernels/abi.hpp (cmake/rcnavGenerated.cmake).
target_include_directories(rcnav_kernels PUBLIC $<BUILD_INTERFACE:${RCNAV_GENERATED_INCLUDE_DIR}>)
install(DIRECTORY ${RCNAV_GENERATED_INCLUDE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Short-spin OpenMP waits (kernels/preinit/omp_wait_policy.cpp): an entry of .preinit_array,
# linked whole into every executable that links rcnav::kernels (shared objects may not have
# one, so they do not get it). Always a static archive, also in shared builds.
add_library(rcnav_omp_wait STATIC ${CMAKE_CURRENT_SOURCE_DIR}/preinit/omp_wait_policy.cpp)
add_library(rcnav::omp_wait ALIAS rcnav_omp_wait)
set_target_properties(rcnav_omp_wait PROPERTIES EXPORT_NAME omp_wait OUTPUT_NAME rcnav_omp_wait
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(rcnav_omp_wait PRIVATE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${RCNAV_GENERATED_INCLUDE_DIR}>)
target_link_libraries(rcnav_omp_wait PRIVATE $<BUILD_INTERFACE:rcnav_flags>)
target_link_libraries(rcnav_kernels INTERFACE
  "$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:$<LINK_LIBRARY:WHOLE_ARCHIVE,rcnav::omp_wait>>")
install(TARGETS rcnav_omp_wait EXPORT rcnav-kernels-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
