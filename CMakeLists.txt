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

# The Python module rcnav (docs/python.md): on by default when CPython's headers (Debian
# python3-dev) and pybind11 (pybind11-dev) are found, off otherwise; off by default in the
# sanitizer build (an ASan extension only loads into a Python run with LD_PRELOAD=libasan).
# The presets pass Python_EXECUTABLE=/usr/bin/python3 (Debian's, with python3-numpy).
find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python_FOUND AND pybind11_FOUND AND NOT RCNAV_SANITIZE)
  set(rcnav_python_default ON)
else()
  set(rcnav_python_default OFF)
endif()
option(RCNAV_PYTHON "Build the rcnav Python module (pybind11)" ${rcnav_python_default})
if(RCNAV_PYTHON)
  if(NOT Python_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "RCNAV_PYTHON=ON needs Python 3 with its headers (python3-dev) and pybind11 (pybind11-dev)")
  endif()
  message(STATUS "rcnav: Python module for ${Python_EXECUTABLE} (${Python_VERSION}), pybind11 ${pybind11_VERSION}")
  add_subdirectory(python)
else()
  message(STATUS "rcnav: no Python module (Python found: ${Python_FOUND}, pybind11 found: ${pybind11_FOUND}, sanitizer: ${RCNAV_SANITIZE})")
endif()

include(cmake/rcnavInstall.cmake)
