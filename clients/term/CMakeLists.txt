# uvd_term: terminal helpers (a stderr progress bar) for the command-line programs, so uvd-sim
# can use them without linking the uvd CLI.
find_package(fmt REQUIRED)

add_library(uvd_term progress_bar.cpp)
uvd_layer_headers(uvd_term PUBLIC clients/term)
target_link_libraries(uvd_term PRIVATE fmt::fmt)
