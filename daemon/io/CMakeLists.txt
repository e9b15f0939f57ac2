add_library(uvd_io npy.cpp)
uvd_layer_headers(uvd_io PUBLIC daemon/io)
target_link_libraries(uvd_io PUBLIC uvd_core)
