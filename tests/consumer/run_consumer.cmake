# Script mode: install rcnav, build the consumer app against the install, run it.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer step failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(LAST_OUTPUT "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${PREFIX} ${APP_BUILD})
run(${CMAKE_COMMAND} --install ${RCNAV_BUILD_DIR} --prefix ${PREFIX})
run(${CMAKE_COMMAND} -S ${APP_SOURCE} -B ${APP_BUILD} -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    "-DCMAKE_CXX_FLAGS=${EXTRA_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${EXTRA_FLAGS}")
run(${CMAKE_COMMAND} --build ${APP_BUILD})
run(${APP_BUILD}/rcnav_consumer)
message("${LAST_OUTPUT}")
