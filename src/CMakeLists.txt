# One folder per module (docs/architecture.md, "Layout"); every .cpp in it belongs to the library.
file(GLOB BESTPICK_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gripper/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/grasp/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/quality/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/perception/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pile/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/synth/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/picks/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cycle/*.cpp)
add_library(bestpick ${BESTPICK_SOURCES})
add_library(bestpick::bestpick ALIAS bestpick)
set_target_properties(bestpick PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  # Installed next to its private dependencies' system paths; $ORIGIN keeps the package relocatable.
  INSTALL_RPATH "$ORIGIN"
  # No bestpick_EXPORTS define (nothing reads it): the shared and the static build then compile every source with
  # the same command, so the release build reuses the Python build's objects from ccache (scripts/ccache.sh).
  DEFINE_SYMBOL "")
target_compile_options(bestpick PRIVATE -Wall -Wextra)
# A unity build (BESTPICK_UNITY_BUILD): the sources are compiled in batches of 8, so that Eigen's, OpenCV's and the
# standard library's headers are parsed once a batch instead of once a file. The files that include CGAL are compiled
# on their own: each is dominated by its own CGAL templates, and apart they compile in parallel. An anonymous
# namespace spans its batch, so file-local names must differ between files.
if(BESTPICK_UNITY_BUILD)
  # The files that include CGAL, found by their includes (a new one needs no list kept by hand).
  foreach(source ${BESTPICK_SOURCES})
    file(STRINGS ${source} cgal_includes REGEX "^#include <CGAL/" LIMIT_COUNT 1)
    if(cgal_includes)
      set_source_files_properties(${source} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
    endif()
  endforeach()
  set_target_properties(bestpick PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
target_include_directories(bestpick
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bestpick
  PUBLIC Eigen3::Eigen
  PRIVATE CGAL::CGAL fcl assimp::assimp ${OpenCV_LIBS} Qhull::qhull_r OpenMP::OpenMP_CXX
          nlohmann_json::nlohmann_json Threads::Threads PNG::PNG)
target_compile_definitions(bestpick PRIVATE BESTPICK_VERSION="${PROJECT_VERSION}")
# CGAL's 2-D arrangements (the plate method's Boolean union) downcast their face handles to a derived type they
# never construct, which UBSan's vptr check reports inside CGAL's headers: not ours to fix; the other checks stay.
if("undefined" IN_LIST BESTPICK_SANITIZE)
  set_source_files_properties(mesh/plate_axis.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()

if(BESTPICK_BUILD_BENCH)
  file(GLOB BESTPICK_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(bestpick-bench ${BESTPICK_BENCH_SOURCES})
  # CGAL only for the baseline of the section-trees benchmark; OpenCV's own SGBM and PNG decoder are the baselines
  # of the cycle's (the library reads PNG through libpng and never links imgcodecs).
  find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d imgcodecs)
  target_link_libraries(bestpick-bench PRIVATE bestpick OpenMP::OpenMP_CXX CGAL::CGAL opencv_core opencv_calib3d
                                               opencv_imgcodecs)
  set_target_properties(bestpick-bench PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
