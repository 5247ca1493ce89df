# kernels: pure numerics (reservoir steps, ridge, spectra, resampling, array I/O). No robots.
include(${PROJECT_SOURCE_DIR}/cmake/rcnavLibrary.cmake)
rcnav_add_library(kernels
  PUBLIC_DEPS Eigen3::Eigen OpenMP::OpenMP_CXX TBB::tbb
  PRIVATE_DEPS ${BLAS_LIBRARIES} ${CHOLMOD_LIBRARY})
target_include_directories(rcnav_kernels PRIVATE ${CHOLMOD_INCLUDE_DIR} ${SPECTRA_INCLUDE_DIR})
