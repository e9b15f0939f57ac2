# core: pure decomposition, relay, rewards, retrieval (Eigen only, no I/O).
add_subdirectory(core)
# io: file formats shared by the CLI and the daemon.
add_subdirectory(io)
foreach(part options encode report bus uvdd)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
