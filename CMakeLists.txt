cmake_minimum_required(VERSION 3.25)
project(rcnav VERSION 0.1.0 LANGUAGES CXX C)

# rcnav: reservoir computing for robot navigation. See ARCHITECTURE.md for the layers.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RCNAV_NATIVE "Compile with -march=native (binary then runs only on CPUs like the build machine)" OFF)
option(RCNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RCNAV_BUILD_TESTS "Build the Catch2 test suite" ON)
option(RCNAV_BUILD_BENCH "Build the Google Benchmark executables" ON)

include(GNUInstallDirs)
include(cmake/rcnavDependencies.cmake)
include(cmake/rcnavOptions.cmake)

add_subdirectory(kernels)
add_subdirectory(engine)
add_subdirectory(sims)
add_subdirectory(experiments)

if(RCNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RCNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/rcnavInstall.cmake)
