# The "link the library" promise, tested: install this build into a scratch prefix, then
# configure, build and run a tiny outside project against it with
# find_package(rcnav CONFIG COMPONENTS kernels engine); the same against a shared engine-only
# build of rcnav; and the configure-time check of Eigen's alignment (run_consumer.cmake).
set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
set(_app_build ${CMAKE_CURRENT_BINARY_DIR}/app-build)
set(_flags "")
if(RCNAV_SANITIZE)
  set(_flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
endif()
set(_launchers "")
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(_launchers "-DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
endif()
add_test(NAME consumer/install_and_link
  COMMAND ${CMAKE_COMMAND}
    -DRCNAV_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DRCNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DPREFIX=${_prefix}
    -DAPP_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/app
    -DAPP_BUILD=${_app_build}
    -DCONFIG=$<CONFIG>
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DNATIVE=${RCNAV_NATIVE}
    -DSANITIZE=${RCNAV_SANITIZE}
    "-DLAUNCHERS=${_launchers}"
    "-DEXTRA_FLAGS=${_flags}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
# COST: start it first, so its builds overlap the many short cases instead of trailing them.
set_tests_properties(consumer/install_and_link PROPERTIES TIMEOUT 1800 COST 10000
  PASS_REGULAR_EXPRESSION "consumer: ok")
