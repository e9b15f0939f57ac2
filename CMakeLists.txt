cmake_minimum_required(VERSION 3.20)
project(uvd VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Every executable lands in build/bin, every library in build/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# `cmake --install build --prefix P`: programs in P/bin, the client library, its headers and
# its CMake and pkg-config files (clients/lib), the Python message types.
include(GNUInstallDirs)

option(UVD_WERROR "Treat warnings in the project's code as errors (on in CI)" OFF)
set(UVD_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined (empty: none)")
option(UVD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; deploy/fuzz.sh runs them)" OFF)

# Every target here is the project's own; third-party headers (Eigen, OpenCV, the lcm-gen
# output) are included as SYSTEM, so -Werror never fires on code that is not ours.
add_compile_options(-Wall -Wextra)
if(UVD_WERROR)
  add_compile_options(-Werror)
endif()
# Fuzzing: every library gets libFuzzer's coverage instrumentation and ASan + UBSan; only the
# fuzz_* targets link libFuzzer's main (tests/fuzz).
if(UVD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "UVD_FUZZ needs clang: configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(UVD_SANITIZE address,undefined)
endif()
# Any report is fatal (no recovery), and -g1 gives the reports file:line at little cost.
# UBSan's vptr check is off: with it, LCM 1.3.1's member-function subscriptions (lcm-cpp.hpp
# templates calling through liblcm's C callbacks) crash even in a ten-line program.
if(UVD_SANITIZE)
  add_compile_options(-fsanitize=${UVD_SANITIZE} -fno-sanitize=vptr -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${UVD_SANITIZE} -fno-sanitize=vptr)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)

enable_testing()

# uvd_layer_headers(TARGET SCOPE FOLDER): TARGET's sources (SCOPE PRIVATE) or its dependents as
# well (PUBLIC) include FOLDER's headers by their path from the project root ("FOLDER/x.h").
# Each folder gets an include root of its own in the build tree, build/layers/<folder>/, holding
# FOLDER as a link to the sources, so a target sees the headers of the libraries it links and no
# others: including one it does not link fails to compile. Which way links and includes may go
# is the layer table, tests/layers/layers.txt, checked by the ctest
# layers_includes_follow_the_table. (Compiler messages name headers by the linked path.)
function(uvd_layer_root folder out)
  string(REPLACE "/" "+" name ${folder})
  set(root ${PROJECT_BINARY_DIR}/layers/${name})
  get_filename_component(parent ${root}/${folder} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  set(${out} ${root} PARENT_SCOPE)
endfunction()
function(uvd_layer_headers target scope folder)
  uvd_layer_root(${folder} root)
  target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${root}>)
endfunction()

# Layers, lowest first (README "Layers"): the wire contract, the daemon's libraries and uvdd,
# the clients, the simulator, and the tests that mirror them.
add_subdirectory(proto_lcm)
add_subdirectory(daemon)
add_subdirectory(clients)
add_subdirectory(sim)
add_subdirectory(tests)
