# Script mode: install rcnav, build the consumer app against the install, run it; then the same
# against a shared, engine-only build of rcnav (BUILD_SHARED_LIBS=ON, RCNAV_ENGINE_ONLY=ON);
# then check that a consumer with another Eigen alignment is stopped at configure time.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer step failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(LAST_OUTPUT "${out}" PARENT_SCOPE)
endfunction()

# The flag a consumer adds (docs/engine.md, "Linking the library").
set(align "-DEIGEN_MAX_ALIGN_BYTES=64")

# Builds and runs the app against PREFIX in BUILD; extra arguments go to its configure step.
function(build_app prefix build)
  file(REMOVE_RECURSE ${build})
  run(${CMAKE_COMMAND} -S ${APP_SOURCE} -B ${build} -G ${GENERATOR}
      -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
      "-DCMAKE_CXX_FLAGS=${align} ${EXTRA_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${EXTRA_FLAGS}" ${ARGN})
  run(${CMAKE_COMMAND} --build ${build})
  run(${build}/rcnav_consumer)
  message("${LAST_OUTPUT}")
endfunction()

# The installed package names its dependencies by imported target, never by a path.
function(check_no_paths prefix)
  file(GLOB target_files ${prefix}/lib*/cmake/rcnav/rcnav-*-targets.cmake)
  if(NOT target_files)
    message(FATAL_ERROR "consumer: no rcnav-*-targets.cmake under ${prefix}")
  endif()
  foreach(f ${target_files})
    file(READ ${f} text)
    if(text MATCHES "/usr/lib")
      message(FATAL_ERROR "consumer: ${f} hard-codes a /usr/lib path")
    endif()
  endforeach()
endfunction()

# 1. This build (static libraries by default), all components installed.
file(REMOVE_RECURSE ${PREFIX})
run(${CMAKE_COMMAND} --install ${RCNAV_BUILD_DIR} --prefix ${PREFIX})
check_no_paths(${PREFIX})
build_app(${PREFIX} ${APP_BUILD})
set(first "${LAST_OUTPUT}")

# 2. Shared, engine-only rcnav, configured like this build. Its build folder sits beside this
# build's (build/<preset>-consumer-shared), so that ccache, which rewrites paths relative to the
# build folder, finds the objects of this build (same compile commands). The Release suite
# checks it; the sanitizer suite skips it (a second sanitized build of kernels and engine, 4-5
# CPU-minutes in CI, for packaging that the sanitizers do not look at).
set(align_prefix ${PREFIX})
if(NOT SANITIZE)
  get_filename_component(build_name ${RCNAV_BUILD_DIR} NAME)
  set(shared_build ${RCNAV_BUILD_DIR}/../${build_name}-consumer-shared)
  set(shared_prefix ${PREFIX}-shared)
  file(REMOVE_RECURSE ${shared_prefix})
  run(${CMAKE_COMMAND} -S ${RCNAV_SOURCE_DIR} -B ${shared_build} -G ${GENERATOR}
      -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DBUILD_SHARED_LIBS=ON -DRCNAV_ENGINE_ONLY=ON
      -DRCNAV_NATIVE=${NATIVE} -DRCNAV_SANITIZE=${SANITIZE} -DRCNAV_PYTHON=OFF ${LAUNCHERS})
  # (RCNAV_PYTHON=OFF: the Python module is built and tested by the main build; here it would
  # only add a compile and pick whatever python3 comes first on PATH.)
  run(${CMAKE_COMMAND} --build ${shared_build})
  run(${CMAKE_COMMAND} --install ${shared_build} --prefix ${shared_prefix})
  check_no_paths(${shared_prefix})
  file(GLOB shared_libs ${shared_prefix}/lib*/librcnav_engine.so*)
  if(NOT shared_libs)
    message(FATAL_ERROR "consumer: no librcnav_engine.so installed by the shared build")
  endif()
  build_app(${shared_prefix} ${APP_BUILD}-shared -DRCNAV_CONSUMER_EXPECT_LIGHT=ON)
  set(align_prefix ${shared_prefix})
else()
  message("consumer: shared engine-only build skipped in the sanitizer suite")
endif()

# 3. Another Eigen alignment (no -DEIGEN_MAX_ALIGN_BYTES=64, no -march): refused at configure.
file(REMOVE_RECURSE ${APP_BUILD}-align)
execute_process(COMMAND ${CMAKE_COMMAND} -S ${APP_SOURCE} -B ${APP_BUILD}-align -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${align_prefix} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "EIGEN_MAX_ALIGN_BYTES=64")
  message(FATAL_ERROR "consumer: a different Eigen alignment was not refused at configure time (${rc})\n${out}\n${err}")
endif()
message("consumer: alignment mismatch refused at configure time")
message("${first}")
