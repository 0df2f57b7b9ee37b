find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE BESTPICK_CPP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/*_test.cpp)
add_executable(bestpick_tests ${BESTPICK_CPP_TESTS})
target_link_libraries(bestpick_tests PRIVATE bestpick GTest::gtest GTest::gtest_main)
target_link_libraries(bestpick_tests PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
# src/ too: white-box tests of private pieces (their headers hold Eigen and bestpick types only).
target_include_directories(bestpick_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp ${PROJECT_SOURCE_DIR}/src)
# Tests read real meshes from ../shared/data and the project's data/ (DESIGN §2).
target_compile_definitions(bestpick_tests PRIVATE
  BESTPICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BESTPICK_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
gtest_discover_tests(bestpick_tests DISCOVERY_TIMEOUT 60)

# The consumer project of tests/packaging built against an install of this tree.
if(BUILD_SHARED_LIBS AND NOT BESTPICK_SANITIZE)
  add_test(NAME packaging.consumer_project
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/packaging
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/packaging -P ${CMAKE_CURRENT_SOURCE_DIR}/packaging/run_test.cmake)
endif()
