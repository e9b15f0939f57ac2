# uvd_bus: typed publish/subscribe hiding LCM.
add_library(uvd_bus bus.cpp lcm_bus.cpp)
target_include_directories(uvd_bus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uvd_bus PUBLIC uvd_lcm_types PRIVATE spdlog::spdlog)
