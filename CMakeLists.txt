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
option(BUILD_SHARED_LIBS "Build rcnav's libraries as shared libraries (default: static)" OFF)
# Only rcnav::kernels and rcnav::engine (no ODE, CLI11; no sims, experiments, executable, tests
# or benchmarks): a light build of the library for other programs.
option(RCNAV_ENGINE_ONLY "Build only the kernels and engine libraries" OFF)
if(RCNAV_ENGINE_ONLY)
  set(RCNAV_BUILD_TESTS OFF)
  set(RCNAV_BUILD_BENCH OFF)
endif()

include(GNUInstallDirs)
include(cmake/rcnavDependencies.cmake)
include(cmake/rcnavGenerated.cmake)
include(cmake/rcnavOptions.cmake)

add_subdirectory(kernels)
add_subdirectory(engine)
if(NOT RCNAV_ENGINE_ONLY)
  add_subdirectory(sims)
  add_subdirectory(experiments)
endif()

if(RCNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RCNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/rcnavInstall.cmake)
