# Generated public headers: rcnav/version.hpp (version macros) and rcnav/kernels/abi.hpp.
set(RCNAV_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated/include)
# rcnav's own code is always compiled with Eigen's 64-byte alignment (the AVX-512 default),
# whatever -march, so results do not depend on the alignment Eigen picks. Not exported:
# consumers choose their own flags and are checked instead (cmake/rcnavConfig.cmake.in).
set(RCNAV_EIGEN_MAX_ALIGN_BYTES 64)
configure_file(${CMAKE_CURRENT_LIST_DIR}/version.hpp.in ${RCNAV_GENERATED_INCLUDE_DIR}/rcnav/version.hpp @ONLY)
configure_file(${CMAKE_CURRENT_LIST_DIR}/abi.hpp.in ${RCNAV_GENERATED_INCLUDE_DIR}/rcnav/kernels/abi.hpp @ONLY)
