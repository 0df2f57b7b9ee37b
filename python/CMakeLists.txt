find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
# 2.12 or newer: older pybind11 (Debian 12 has 2.10) crashes converting arrays under numpy 2.
find_package(pybind11 2.12 CONFIG REQUIRED)

# One <module>_py.cpp per module (STYLE.md), each with a Define<Module>() called from module.cpp.
file(GLOB BESTPICK_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_core ${BESTPICK_BINDING_SOURCES})
target_link_libraries(_core PRIVATE bestpick)
target_compile_definitions(_core PRIVATE BESTPICK_VERSION="${PROJECT_VERSION}")
# The binding files spend most of their compile in pybind11's and Eigen's templates, the same in each: in batches
# of up to 8 files (a unity build, src/CMakeLists.txt) they take about a third of the time they take one by one.
if(BESTPICK_UNITY_BUILD)
  set_target_properties(_core PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()

if(SKBUILD)
  install(TARGETS _core LIBRARY DESTINATION bestpick)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION bestpick/data)
endif()
