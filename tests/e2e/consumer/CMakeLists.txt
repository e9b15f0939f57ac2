# A lab's own project using an installed uvd: find_package(uvd) and uvd::client only, no path
# into uvd's source or build tree. The client goes into a shared library (it must link as
# position-independent code) that the program links. install_consumer_test.sh builds it.
cmake_minimum_required(VERSION 3.20)
project(uvd_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(uvd 0.1 REQUIRED)

add_library(robot_plugin SHARED robot_plugin.cpp)
target_link_libraries(robot_plugin PRIVATE uvd::client)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE robot_plugin)
