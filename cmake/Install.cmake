# Only the shared library is packaged: its private dependencies are linked inside it.
if(NOT BUILD_SHARED_LIBS)
  message(STATUS "bestpick: static build, no CMake package installed")
  return()
endif()

include(CMakePackageConfigHelpers)

install(TARGETS bestpick EXPORT bestpickTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/bestpick DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET bestpick-bench)
  install(TARGETS bestpick-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/bestpick)

set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/bestpick)
install(EXPORT bestpickTargets NAMESPACE bestpick:: DESTINATION ${_cmake_dir})
configure_package_config_file(cmake/bestpickConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/bestpickConfig.cmake INSTALL_DESTINATION ${_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bestpickConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bestpickConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/bestpickConfigVersion.cmake DESTINATION ${_cmake_dir})
