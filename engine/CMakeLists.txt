# engine: ESN models, readouts, classification, metrics, cross-validation, sweeps.
include(${PROJECT_SOURCE_DIR}/cmake/rcnavLibrary.cmake)
rcnav_add_library(engine
  PUBLIC_DEPS rcnav::kernels TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE_DEPS tomlplusplus::tomlplusplus fmt::fmt)
# GCC 12 warns "'__Y' may be used uninitialized" inside its own avx512fintrin.h whenever an
# Eigen reduction is inlined with -march=native (the intrinsics initialise a variable from
# itself; GCC 13 no longer warns). A false positive in the compiler's header: silence only it.
if(RCNAV_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(rcnav_engine PRIVATE -Wno-maybe-uninitialized)
endif()
