# Installs the build tree into a prefix, moves the prefix elsewhere (the package must be relocatable), then
# configures, builds and runs the consumer project against the moved prefix.
# Arguments: BUILD_DIR, SOURCE_DIR (this folder), WORK_DIR.
file(REMOVE_RECURSE "${WORK_DIR}")
set(first "${WORK_DIR}/install")
set(moved "${WORK_DIR}/moved-prefix")

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "failed (${result}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${first}")
file(RENAME "${first}" "${moved}")
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/consumer" -G Ninja "-DCMAKE_PREFIX_PATH=${moved}")
run(${CMAKE_COMMAND} --build "${WORK_DIR}/consumer")
run("${WORK_DIR}/consumer/consumer")
