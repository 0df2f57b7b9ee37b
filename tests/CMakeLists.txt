find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE BESTPICK_CPP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/*_test.cpp)
add_executable(bestpick_tests ${BESTPICK_CPP_TESTS})
target_link_libraries(bestpick_tests PRIVATE bestpick GTest::gtest GTest::gtest_main)
target_link_libraries(bestpick_tests PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
# src/ too: white-box tests of private pieces (their headers hold Eigen and bestpick types only).
target_include_directories(bestpick_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp ${PROJECT_SOURCE_DIR}/src)
# Tests read the project's data/ and the third-party meshes of tests/data/ (see its PROVENANCE.md).
target_compile_definitions(bestpick_tests PRIVATE BESTPICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(bestpick_tests DISCOVERY_TIMEOUT 60)
# Under UBSan (scripts/test-sanitizers.sh) the library is instrumented and, unless BESTPICK_SANITIZE_TESTS is ON,
# the tests' own code is not: it compiles 1.7 times as fast that way (the sanitized build is CI's longest step),
# and it is the library the tests drive that UBSan is there to check. AddressSanitizer stays on everywhere: it
# changes what headers compile to (Eigen's aligned allocation), which must be the same on both sides.
option(BESTPICK_SANITIZE_TESTS "With BESTPICK_SANITIZE, instrument the test code with UBSan too" OFF)
if("undefined" IN_LIST BESTPICK_SANITIZE AND NOT BESTPICK_SANITIZE_TESTS)
  target_compile_options(bestpick_tests PRIVATE -fno-sanitize=undefined)
endif()

# The consumer project of tests/packaging, and the README's C++ start, each built against an install of this tree.
if(BUILD_SHARED_LIBS AND NOT BESTPICK_SANITIZE)
  add_test(NAME packaging.consumer_project
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/packaging
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/packaging -P ${CMAKE_CURRENT_SOURCE_DIR}/packaging/run_test.cmake)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME packaging.readme_cpp_start
      COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DREADME=${PROJECT_SOURCE_DIR}/README.md
              -DPYTHON=${Python3_EXECUTABLE} -DEXTRACT=${CMAKE_CURRENT_SOURCE_DIR}/docs_blocks.py
              -DDATA_DIR=${PROJECT_SOURCE_DIR}/data -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/readme-start
              -P ${CMAKE_CURRENT_SOURCE_DIR}/packaging/run_test.cmake)
  endif()
endif()

# The memory benchmark's child processes (bestpick-bench re-run with --child) work and the 50,000-triangle rows meet
# the goal. Under the sanitizers the memory figures mean nothing: not there.
if(BESTPICK_BUILD_BENCH AND NOT BESTPICK_SANITIZE)
  add_test(NAME bench.generate_memory_quick
    COMMAND bestpick-bench --filter generate-memory --quick WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(bench.generate_memory_quick PROPERTIES
    PASS_REGULAR_EXPRESSION "crossing shells .* united.*worst peak: [0-9.]+ GB, goal 4 GB: met"
    FAIL_REGULAR_EXPRESSION "MISSED|error")
endif()
