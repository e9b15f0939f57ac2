# Tests of the bus over real LCM (memq://, in-process).
add_executable(bus_test bus_test.cpp)
target_link_libraries(bus_test PRIVATE uvd_bus GTest::gtest_main)
gtest_discover_tests(bus_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
