# Tests of uvd_encode and uvd_report: real OpenCV decoding of media the tests write themselves.
add_library(uvd_test_media STATIC test_media.cpp)
target_link_libraries(uvd_test_media PUBLIC uvd_encode)

add_executable(make_test_media make_test_media.cpp)
target_link_libraries(make_test_media PRIVATE uvd_test_media)
