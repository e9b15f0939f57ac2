# uvd_client: the library robot stacks, simulators and policies link to talk to uvdd.
add_library(uvd_client uvd_client.cpp)
uvd_layer_headers(uvd_client PUBLIC clients/lib)
target_include_directories(uvd_client PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/uvd>)
target_link_libraries(uvd_client PUBLIC uvd_lcm_types uvd_proto uvd_image_codec uvd_bus)

# Example: follow a task with frames from a video or an image folder and print the rewards.
add_executable(uvd_client_example example.cpp)
target_link_libraries(uvd_client_example PRIVATE uvd_client uvd_encode uvd_options)

# The installable client (`cmake --install`): uvd_client and the libraries it needs (the wire
# contract, the image codec, the bus), static and position-independent so they also link into
# shared objects; exported as uvd::client by find_package(uvd) and as the pkg-config package
# uvd-client. Headers: the public names below.
set(UVD_CLIENT_LIBRARIES uvd_client uvd_bus uvd_image_codec uvd_proto)
set_target_properties(${UVD_CLIENT_LIBRARIES} PROPERTIES POSITION_INDEPENDENT_CODE ON)
set_target_properties(uvd_client PROPERTIES EXPORT_NAME client)
set_target_properties(uvd_bus PROPERTIES EXPORT_NAME bus)
set_target_properties(uvd_image_codec PROPERTIES EXPORT_NAME image_codec)
set_target_properties(uvd_proto PROPERTIES EXPORT_NAME proto)
set_target_properties(uvd_lcm_types PROPERTIES EXPORT_NAME lcm_types)
install(TARGETS ${UVD_CLIENT_LIBRARIES} uvd_lcm_types EXPORT uvdTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

# The public API: the installed headers, under names that do not spell the source layout. The
# include root is P/include/uvd (as opencv4/opencv2), and everything is in it:
#   uvd/client.h               the client library (clients/lib/uvd_client.h)
#   uvd/bus.h                  the bus a client may share (daemon/bus/bus.h)
#   uvd/proto/*.h              the wire contract (proto_lcm/*.h)
#   uvd/*.hpp, bot_core/*.hpp  the generated message types (proto_lcm/CMakeLists.txt)
# The installed headers include each other by these names, so the build tree has them too, as
# links in build/include/uvd/ (an include root of uvd_client and uvd_image_codec); the layer
# check (tests/layers) resolves the names there.
set(UVD_PUBLIC_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
function(uvd_public_header source name)
  set(link ${UVD_PUBLIC_INCLUDE_DIR}/uvd/${name})
  get_filename_component(folder ${link} DIRECTORY)
  file(MAKE_DIRECTORY ${folder})
  file(CREATE_LINK ${source} ${link} SYMBOLIC)
  get_filename_component(subfolder uvd/${name} DIRECTORY)
  get_filename_component(file ${name} NAME)
  install(FILES ${source} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/uvd/${subfolder} RENAME ${file})
endfunction()
uvd_public_header(${CMAKE_CURRENT_SOURCE_DIR}/uvd_client.h client.h)
uvd_public_header(${PROJECT_SOURCE_DIR}/daemon/bus/bus.h bus.h)
file(GLOB UVD_PROTO_HEADERS ${PROJECT_SOURCE_DIR}/proto_lcm/*.h)
foreach(header ${UVD_PROTO_HEADERS})
  get_filename_component(name ${header} NAME)
  uvd_public_header(${header} proto/${name})
endforeach()
target_include_directories(uvd_client PUBLIC $<BUILD_INTERFACE:${UVD_PUBLIC_INCLUDE_DIR}>)
target_include_directories(uvd_image_codec PUBLIC $<BUILD_INTERFACE:${UVD_PUBLIC_INCLUDE_DIR}>)
target_include_directories(uvd_bus PUBLIC $<BUILD_INTERFACE:${UVD_PUBLIC_INCLUDE_DIR}>)

include(CMakePackageConfigHelpers)
set(UVD_CMAKE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uvd)
install(EXPORT uvdTargets NAMESPACE uvd:: DESTINATION ${UVD_CMAKE_DESTINATION})
configure_package_config_file(uvdConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/uvdConfig.cmake
                              INSTALL_DESTINATION ${UVD_CMAKE_DESTINATION})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uvdConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uvdConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/uvdConfigVersion.cmake
        DESTINATION ${UVD_CMAKE_DESTINATION})
# pkg-config: the prefix relative to the .pc file, so `--prefix P` at install time holds.
file(RELATIVE_PATH UVD_PC_PREFIX_FROM_PCFILEDIR /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(uvd-client.pc.in ${CMAKE_CURRENT_BINARY_DIR}/uvd-client.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uvd-client.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
