# uvd_bus: typed publish/subscribe hiding LCM.
add_library(uvd_bus bus.cpp lcm_bus.cpp)
uvd_layer_headers(uvd_bus PUBLIC daemon/bus)
target_include_directories(uvd_bus PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/uvd>)
target_link_libraries(uvd_bus PUBLIC uvd_lcm_types PRIVATE spdlog::spdlog)
