find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
# 2.12 or newer: older pybind11 (Debian 12 has 2.10) crashes converting arrays under numpy 2.
find_package(pybind11 2.12 CONFIG REQUIRED)

pybind11_add_module(_core
  src/module.cpp
  src/core_py.cpp
  src/mesh_py.cpp
  src/gripper_py.cpp)
target_link_libraries(_core PRIVATE bestpick)
target_compile_definitions(_core PRIVATE BESTPICK_VERSION="${PROJECT_VERSION}")

if(SKBUILD)
  install(TARGETS _core LIBRARY DESTINATION bestpick)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION bestpick/data)
endif()
