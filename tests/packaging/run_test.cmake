# Installs the build tree into a prefix, moves the prefix elsewhere (the package must be relocatable), then
# configures, builds and runs a consumer project against the moved prefix.
# Arguments: BUILD_DIR, WORK_DIR, and either SOURCE_DIR (this folder: the consumer project, executable `consumer`)
# or README with PYTHON and EXTRACT (the README's C++ start: its runnable cmake and cpp blocks, extracted by
# tests/docs_blocks.py into a project of their own, executable `app`, run with the project's data/ folder, DATA_DIR).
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

if(DEFINED README)
  set(SOURCE_DIR "${WORK_DIR}/readme-start")
  file(MAKE_DIRECTORY "${SOURCE_DIR}")
  run("${PYTHON}" "${EXTRACT}" "${README}" cmake "${SOURCE_DIR}/CMakeLists.txt")
  run("${PYTHON}" "${EXTRACT}" "${README}" cpp "${SOURCE_DIR}/main.cpp")
  set(command "${WORK_DIR}/consumer/app" "${DATA_DIR}")
else()
  set(command "${WORK_DIR}/consumer/consumer")
endif()

run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${first}")
file(RENAME "${first}" "${moved}")
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/consumer" -G Ninja "-DCMAKE_PREFIX_PATH=${moved}")
run(${CMAKE_COMMAND} --build "${WORK_DIR}/consumer")
run(${command})
