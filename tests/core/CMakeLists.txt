foreach(name decompose baselines goal_relay reward retrieval)
  add_executable(${name}_test ${name}_test.cpp)
  target_link_libraries(${name}_test PRIVATE uvd_core GTest::gtest_main)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 30)
endforeach()

add_executable(bench_decompose bench_decompose.cpp)
target_link_libraries(bench_decompose PRIVATE uvd_core benchmark::benchmark)
