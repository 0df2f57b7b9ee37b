# A consumer of the installed package: find_package + target_link_libraries, nothing else.
cmake_minimum_required(VERSION 3.22)
project(bestpick_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(bestpick CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE bestpick::bestpick)
