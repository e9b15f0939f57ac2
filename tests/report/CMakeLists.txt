# Tests of uvd_report: figures drawn from a real encoded scene (the test media of tests/encode).
add_executable(report_test report_test.cpp)
target_link_libraries(report_test PRIVATE uvd_test_media uvd_report GTest::gtest_main)
gtest_discover_tests(report_test DISCOVERY_TIMEOUT 30)
