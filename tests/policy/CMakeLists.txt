# Tests of the learned policy: labels, model on disk, and the CI short version of the evaluation
# (real MuJoCo, real EGL rendering, real libtorch training).
add_executable(policy_test policy_test.cpp)
target_link_libraries(policy_test PRIVATE uvd_policy GTest::gtest_main)
target_compile_options(policy_test PRIVATE -Werror)
gtest_discover_tests(policy_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

add_executable(policy_learns_test policy_learns_test.cpp)
target_link_libraries(policy_learns_test PRIVATE uvd_policy GTest::gtest_main)
target_compile_options(policy_learns_test PRIVATE -Werror)
gtest_discover_tests(policy_learns_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1200)
