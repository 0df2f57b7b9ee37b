add_library(bestpick
  core/error.cpp
  core/log.cpp
  core/progress.cpp
  core/pose.cpp
  core/units.cpp
  core/file_io.cpp
  core/json.cpp
  mesh/triangle_mesh.cpp
  mesh/mesh_io.cpp
  mesh/topology.cpp
  mesh/repair.cpp
  mesh/mass_properties.cpp
  mesh/wireframe.cpp
  mesh/conrod.cpp
  gripper/gripper.cpp
  io/wireframe_json.cpp
  io/gripper_json.cpp
)
add_library(bestpick::bestpick ALIAS bestpick)
set_target_properties(bestpick PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  # Installed next to its private dependencies' system paths; $ORIGIN keeps the package relocatable.
  INSTALL_RPATH "$ORIGIN")
target_compile_options(bestpick PRIVATE -Wall -Wextra)
target_include_directories(bestpick
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bestpick
  PUBLIC Eigen3::Eigen
  PRIVATE CGAL::CGAL fcl assimp::assimp ${OpenCV_LIBS} Qhull::qhull_r OpenMP::OpenMP_CXX
          nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(bestpick PRIVATE BESTPICK_VERSION="${PROJECT_VERSION}")

if(BESTPICK_BUILD_BENCH)
  add_executable(bestpick-bench bench/bench_main.cpp)
  target_link_libraries(bestpick-bench PRIVATE bestpick OpenMP::OpenMP_CXX)
  set_target_properties(bestpick-bench PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
