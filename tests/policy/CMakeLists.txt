# Tests of the learned policy: goal labels, the MLP's interface, the model on disk (real libtorch).
add_executable(policy_test policy_test.cpp)
target_link_libraries(policy_test PRIVATE uvd_policy GTest::gtest_main)
gtest_discover_tests(policy_test DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)

# A policy trained on a few demonstrations of one subtask completes it from new initial states;
# an untrained one does not (real MuJoCo, EGL and libtorch; the slowest test, ~8 min).
add_test(NAME policy_learns
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/policy_learns_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(policy_learns PROPERTIES TIMEOUT 1800)
