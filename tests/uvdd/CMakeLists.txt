# Tests of uvdd (daemon/uvdd): unit tests of its parts and the daemon in-process over LCM memq://.
foreach(name config task_store work_queue demo_recorder index_ranges error_limiter daemon
             daemon_bad_input daemon_intake outputs live_follower daemon_get_task daemon_embedding
             daemon_memory memory_budget)
  add_executable(${name}_test ${name}_test.cpp)
  target_link_libraries(${name}_test PRIVATE uvdd_lib uvd_client uvd_test_media GTest::gtest_main)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
endforeach()

add_test(NAME uvdd_config_errors_exit_2
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/config_cli_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(uvdd_config_errors_exit_2 PROPERTIES TIMEOUT 120)
