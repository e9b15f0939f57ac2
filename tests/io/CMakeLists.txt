add_executable(npy_test npy_test.cpp)
target_link_libraries(npy_test PRIVATE uvd_io GTest::gtest_main)
gtest_discover_tests(npy_test DISCOVERY_TIMEOUT 30)
