# rcnav's Python module (docs/python.md): the pybind11 extension rcnav._core over the kernels
# and engine, and the pure-Python package rcnav around it. The build lays out an importable
# package in ${CMAKE_CURRENT_BINARY_DIR} (build/release/python): PYTHONPATH=build/release/python.
# NO_EXTRAS: no link-time optimisation, a serial pass at link time that buys nothing here: the
# module is a thin layer over the static engine, whose objects are not LTO-compiled.
pybind11_add_module(rcnav_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(rcnav_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/rcnav)
# rcnav_flags: warnings (-Werror in CI), EIGEN_MAX_ALIGN_BYTES (the library's ABI), -march.
target_link_libraries(rcnav_python PRIVATE rcnav::engine rcnav_flags)

# The pure-Python files, copied next to the extension at build time.
set(rcnav_python_sources ${CMAKE_CURRENT_SOURCE_DIR}/rcnav/__init__.py)
add_custom_command(TARGET rcnav_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${rcnav_python_sources} ${CMAKE_CURRENT_BINARY_DIR}/rcnav/
  COMMENT "rcnav Python package in ${CMAKE_CURRENT_BINARY_DIR}/rcnav")

# Installed with the library: <prefix>/${RCNAV_PYTHON_INSTALL_DIR}/rcnav.
set(RCNAV_PYTHON_INSTALL_DIR
  "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
  CACHE STRING "Where cmake --install puts the rcnav Python package (relative to the prefix)")
install(TARGETS rcnav_python LIBRARY DESTINATION ${RCNAV_PYTHON_INSTALL_DIR}/rcnav)
install(FILES ${rcnav_python_sources} DESTINATION ${RCNAV_PYTHON_INSTALL_DIR}/rcnav)

# pytest (Debian python3-pytest) through CTest. Not in the sanitizer build: an extension
# compiled with ASan only loads into a Python started with LD_PRELOAD=libasan, and CPython's
# own allocations then flood LeakSanitizer; the C++ it binds is covered there by the Catch2
# suite.
if(RCNAV_BUILD_TESTS AND NOT RCNAV_SANITIZE)
  # A C++ program that trains and saves models with the engine alone (no bindings), so the
  # tests can check that folders written by C++ load in Python.
  add_executable(rcnav_python_fixture tests/save_models.cpp)
  target_link_libraries(rcnav_python_fixture PRIVATE rcnav::engine rcnav_flags)
  add_test(NAME python/pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python/pytest PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;RCNAV_PYTHON_FIXTURE=$<TARGET_FILE:rcnav_python_fixture>;RCNAV_EXE=$<TARGET_FILE:rcnav>;RCNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
