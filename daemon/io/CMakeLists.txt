add_library(uvd_io npy.cpp)
target_link_libraries(uvd_io PUBLIC uvd_core)
