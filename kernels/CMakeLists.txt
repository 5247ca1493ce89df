# kernels: pure numerics (reservoir steps, ridge, spectra, resampling, array I/O). No robots.
include(${PROJECT_SOURCE_DIR}/cmake/rcnavLibrary.cmake)
rcnav_add_library(kernels
  PUBLIC_DEPS Eigen3::Eigen OpenMP::OpenMP_CXX TBB::tbb
  PRIVATE_DEPS BLAS::BLAS CHOLMOD::CHOLMOD)
target_include_directories(rcnav_kernels PRIVATE ${SPECTRA_INCLUDE_DIR})
# Generated public headers: rcnav/version.hpp and rcnav/kernels/abi.hpp (cmake/rcnavGenerated.cmake).
target_include_directories(rcnav_kernels PUBLIC $<BUILD_INTERFACE:${RCNAV_GENERATED_INCLUDE_DIR}>)
install(DIRECTORY ${RCNAV_GENERATED_INCLUDE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
