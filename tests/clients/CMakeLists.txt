# Tests of the client library, against an in-process uvdd over LCM memq://.
add_executable(client_test client_test.cpp)
target_link_libraries(client_test PRIVATE uvd_client uvdd_lib uvd_test_media GTest::gtest_main)
gtest_discover_tests(client_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
