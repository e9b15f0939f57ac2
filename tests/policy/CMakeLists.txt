# Tests of the learned policy: goal labels, the MLP's interface, the model on disk (real libtorch).
add_executable(policy_test policy_test.cpp)
target_link_libraries(policy_test PRIVATE uvd_policy GTest::gtest_main)
gtest_discover_tests(policy_test DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)
