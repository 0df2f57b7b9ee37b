cmake_minimum_required(VERSION 3.22)
project(bestpick VERSION 0.1.0 LANGUAGES CXX)

# Vision-guided bin-picking: offline grasp sets, online clear picks (see README.md).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release is -O2 (not CMake's -O3): the speed targets are set at -O2.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "" FORCE)

option(BESTPICK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BESTPICK_BUILD_PYTHON "Build the pybind11 module bestpick._core" OFF)
option(BESTPICK_BUILD_BENCH "Build the bestpick-bench executable" ON)
option(BESTPICK_UNITY_BUILD "Compile the library and the bindings in batches of files (faster from scratch)" ON)
set(BESTPICK_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address;undefined")
option(BUILD_SHARED_LIBS "Build libbestpick as a shared library" ON)

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/Sanitizers.cmake)

add_subdirectory(src)

if(BESTPICK_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(BESTPICK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The relocatable CMake package: find_package(bestpick CONFIG) gives bestpick::bestpick.
# The Python wheel (scikit-build-core) installs only the extension module and data.
if(NOT SKBUILD)
  include(cmake/Install.cmake)
endif()
