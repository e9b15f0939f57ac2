# uvd_bus: typed publish/subscribe hiding LCM.
add_library(uvd_bus bus.cpp lcm_bus.cpp)
uvd_layer_headers(uvd_bus PUBLIC daemon/bus)
target_include_directories(uvd_bus PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/uvd>)
# bus.h runs the wire checks of uvd_proto before every decode; it is an installed header, so it
# includes them by their public name (uvd/proto/wire_check.h, an include root set in clients/lib).
target_link_libraries(uvd_bus PUBLIC uvd_lcm_types uvd_proto PRIVATE spdlog::spdlog)
