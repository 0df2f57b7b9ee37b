# libFuzzer targets of bestpick's file loaders, under AddressSanitizer + UndefinedBehaviorSanitizer.
# A project of its own, so that the normal build is untouched:
#   cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build build/fuzz
# scripts/test-fuzz.sh builds and runs them; targets.txt lists them.
cmake_minimum_required(VERSION 3.22)
project(bestpick_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# -O1: fast enough to fuzz; line tables only: stacks with files and lines at a fifth less compile time than -g.
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -gline-tables-only")

get_filename_component(BESTPICK_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
list(APPEND CMAKE_MODULE_PATH "${BESTPICK_ROOT}/cmake")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)

set(SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

# The library code the loaders run, with libFuzzer's coverage. Only these sources, not the whole library: the
# CGAL-heavy modules (solid preparation, skeleton, plate axis, repair) would multiply the build time.
# core/ and io/ are globbed so that new files of the JSON reader are picked up.
file(GLOB FUZZ_LOADER_SOURCES CONFIGURE_DEPENDS ${BESTPICK_ROOT}/src/core/*.cpp ${BESTPICK_ROOT}/src/io/*.cpp)
list(APPEND FUZZ_LOADER_SOURCES
  ${BESTPICK_ROOT}/src/mesh/assimp_import.cpp
  ${BESTPICK_ROOT}/src/mesh/mesh_io.cpp
  ${BESTPICK_ROOT}/src/mesh/mesh_readers.cpp
  ${BESTPICK_ROOT}/src/mesh/triangle_mesh.cpp
  ${BESTPICK_ROOT}/src/mesh/wireframe.cpp
  ${BESTPICK_ROOT}/src/mesh/wireframe_method.cpp
  ${BESTPICK_ROOT}/src/quality/generate_options.cpp
  ${BESTPICK_ROOT}/src/gripper/gripper.cpp
  ${BESTPICK_ROOT}/src/pile/bin.cpp
  ${BESTPICK_ROOT}/src/perception/camera.cpp
  ${BESTPICK_ROOT}/src/perception/disparity.cpp)
# Building a pile model from a scene is not a loader (and needs the whole pile module).
list(FILTER FUZZ_LOADER_SOURCES EXCLUDE REGEX "/io/pile_from_scene\\.cpp$")
# The grasp-set reader checks the recorded parameters against quality/generate_options.cpp's table, which needs
# only the names of the wire-frame methods (mesh/wireframe_method.cpp), not the generator.
add_library(bestpick_fuzz_support STATIC ${FUZZ_LOADER_SOURCES})
target_include_directories(bestpick_fuzz_support PUBLIC ${BESTPICK_ROOT}/include ${BESTPICK_ROOT}/src)
target_compile_options(bestpick_fuzz_support PRIVATE ${SANITIZERS})
set_source_files_properties(${FUZZ_LOADER_SOURCES} PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
# assimp's child process gets 5 s, well inside libFuzzer's time-out for one input (the product's is 60 s).
target_compile_definitions(bestpick_fuzz_support PRIVATE BESTPICK_VERSION="fuzz" BESTPICK_CHILD_SECONDS_CAP=5)
target_link_libraries(bestpick_fuzz_support
  PUBLIC Eigen3::Eigen assimp::assimp ${OpenCV_LIBS} nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
         Threads::Threads PNG::PNG)

# The harness (fuzz_loaders.cpp): sanitizers, no coverage (its own branches would only distract the fuzzer).
add_library(bestpick_fuzz_harness STATIC ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_loaders.cpp
                                         ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_contract.cpp)
target_compile_options(bestpick_fuzz_harness PRIVATE ${SANITIZERS})
target_link_libraries(bestpick_fuzz_harness PUBLIC bestpick_fuzz_support)

# One executable per loader line of targets.txt: its name and the extension its input is saved with.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/targets.txt FUZZ_TARGET_LINES REGEX "^[a-z]")
foreach(line IN LISTS FUZZ_TARGET_LINES)
  string(REGEX REPLACE "[ \t]+" ";" fields "${line}")
  list(GET fields 0 name)
  list(GET fields 1 extension)
  if(name STREQUAL "generate")
    continue()  # the whole-pipeline target, below
  endif()
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_main.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE BESTPICK_FUZZ_TARGET="${name}" BESTPICK_FUZZ_EXTENSION="${extension}")
  target_compile_options(fuzz_${name} PRIVATE ${SANITIZERS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${name} PRIVATE bestpick_fuzz_harness)
endforeach()

# The whole-pipeline target (fuzz_generate.cpp): generate on a mesh file's bytes. It links a release build of the
# whole library, BESTPICK_LIBRARY (scripts/test-fuzz.sh passes build/release/src/libbestpick.so, which
# scripts/test.sh builds), instead of compiling the CGAL-heavy modules once more; the harness alone is sanitized.
set(BESTPICK_LIBRARY "" CACHE FILEPATH "libbestpick.so of a release build, for the whole-pipeline target")
if(BESTPICK_LIBRARY)
  add_executable(fuzz_generate ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_generate.cpp ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_contract.cpp)
  target_include_directories(fuzz_generate PRIVATE ${BESTPICK_ROOT}/include)
  target_compile_options(fuzz_generate PRIVATE ${SANITIZERS} -fsanitize=fuzzer-no-link)
  target_link_options(fuzz_generate PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_generate PRIVATE ${BESTPICK_LIBRARY} Eigen3::Eigen)
endif()
