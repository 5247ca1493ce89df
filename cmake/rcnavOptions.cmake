# Compiler flags shared by every rcnav target, through the interface target rcnav_flags
# (linked privately, never exported: consumers get none of these).
add_library(rcnav_flags INTERFACE)
target_compile_options(rcnav_flags INTERFACE -Wall -Wextra -Wno-unused-parameter)
target_compile_definitions(rcnav_flags INTERFACE EIGEN_MAX_ALIGN_BYTES=${RCNAV_EIGEN_MAX_ALIGN_BYTES})
if(RCNAV_NATIVE)
  # Opt-in: the binary then needs the build machine's instruction set (AVX-512 here).
  target_compile_options(rcnav_flags INTERFACE -march=native)
endif()

# Known GCC 12 false positives, silenced here once (fixed in GCC 13):
# - "'__Y' may be used uninitialized" inside GCC's own avx512fintrin.h whenever Eigen's
#   reductions and products are inlined with -march=native (GCC bug 105593: the intrinsics
#   initialise a vector from itself). Middle-end warnings after inlining ignore the
#   system-header status of the file, so they can only be switched off per flag; this is done
#   only where they arise (GCC 12 with RCNAV_NATIVE), so the portable and sanitizer builds
#   still check rcnav's own code for (maybe-)uninitialized variables.
# - -Wrestrict and -Wstringop-overread inside libstdc++'s std::string when operator+ and
#   char_traits::copy are inlined at -O2/-O3 (GCC bugs 105329, 105651). Release only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  if(RCNAV_NATIVE)
    target_compile_options(rcnav_flags INTERFACE -Wno-maybe-uninitialized -Wno-uninitialized)
  endif()
  target_compile_options(rcnav_flags INTERFACE
    $<$<CONFIG:Release,RelWithDebInfo,MinSizeRel>:-Wno-restrict -Wno-stringop-overread>)
endif()

# CI builds rcnav's own sources (libraries, executable, tests, benchmarks) with -Werror;
# scripts/test.sh turns this on when CI=true.
option(RCNAV_WERROR "Treat compiler warnings in rcnav's own sources as errors" OFF)
if(RCNAV_WERROR)
  target_compile_options(rcnav_flags INTERFACE -Werror)
endif()

if(RCNAV_SANITIZE)
  target_compile_options(rcnav_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(rcnav_flags INTERFACE -fsanitize=address,undefined)
endif()
