find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# Unit tests mirror the source tree; each folder adds its own test executables.
foreach(part core io cli encode report bus daemon options proto_lcm clients sim e2e bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
