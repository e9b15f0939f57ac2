# Tests of the client library (clients/lib), against an in-process uvdd over LCM memq://.
add_executable(client_test client_test.cpp hostile_outputs_test.cpp)
target_link_libraries(client_test PRIVATE uvd_client uvdd_lib uvd_test_media GTest::gtest_main)
gtest_discover_tests(client_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# The client library's link closure: a program linking only uvd_client links no OpenCV dnn and
# no OpenSSL. --no-as-needed records every library of the link line as a dependency, so the
# check sees what uvd_client drags in, not only what the program happens to call.
add_executable(client_only client_only.cpp)
target_link_libraries(client_only PRIVATE uvd_client)
target_link_options(client_only PRIVATE -Wl,--no-as-needed)
add_test(NAME client_links_no_dnn_no_crypto
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_client_links.sh $<TARGET_FILE:client_only>)
