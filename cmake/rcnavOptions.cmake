# Compiler flags shared by every rcnav target, through the interface target rcnav_flags.
add_library(rcnav_flags INTERFACE)
target_compile_options(rcnav_flags INTERFACE -Wall -Wextra -Wno-unused-parameter)
if(RCNAV_NATIVE)
  # Opt-in: the binary then needs the build machine's instruction set (AVX-512 here).
  target_compile_options(rcnav_flags INTERFACE -march=native)
endif()
if(RCNAV_SANITIZE)
  target_compile_options(rcnav_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(rcnav_flags INTERFACE -fsanitize=address,undefined)
endif()
