# Tests of the generated LCM types and the lcm-spy jar.
add_executable(lcm_types_test lcm_types_test.cpp)
target_link_libraries(lcm_types_test PRIVATE uvd_lcm_types GTest::gtest_main)
target_compile_definitions(lcm_types_test PRIVATE UVD_PROTO_LCM_DIR="${PROJECT_SOURCE_DIR}/proto_lcm")
# lcm-gen's decode() reads its hash through a pointer GCC cannot follow once inlined here.
target_compile_options(lcm_types_test PRIVATE -Wno-maybe-uninitialized)
gtest_discover_tests(lcm_types_test DISCOVERY_TIMEOUT 30)

# uvd_proto: error codes, default URL, mode names, channels, ids, paging, wire checks.
add_executable(proto_test error_code_test.cpp lcm_url_test.cpp modes_test.cpp channels_test.cpp
                          data_dir_test.cpp ids_test.cpp paging_test.cpp shard_test.cpp
                          wire_check_test.cpp)
target_link_libraries(proto_test PRIVATE uvd_proto GTest::gtest_main)
gtest_discover_tests(proto_test DISCOVERY_TIMEOUT 30)

# The wire-image codec, on real JPEG/PNG bytes written by OpenCV (test media from tests/encode).
add_executable(image_decode_test image_decode_test.cpp)
target_link_libraries(image_decode_test PRIVATE uvd_image_codec uvd_test_media GTest::gtest_main)
gtest_discover_tests(image_decode_test DISCOVERY_TIMEOUT 30)
add_executable(image_codec_test image_codec_test.cpp)
target_link_libraries(image_codec_test PRIVATE uvd_image_codec GTest::gtest_main)
gtest_discover_tests(image_codec_test DISCOVERY_TIMEOUT 30)

# The Python bindings (lcm-gen -p) against the C++ types, every type, both directions.
add_executable(lcm_roundtrip lcm_roundtrip.cpp)
target_link_libraries(lcm_roundtrip PRIVATE uvd_lcm_types)
target_compile_options(lcm_roundtrip PRIVATE -Wno-maybe-uninitialized)  # as lcm_types_test
# The types are uvdpy.msg.<package>.<type>; importing them imports uvdpy, its extension too.
add_dependencies(lcm_roundtrip uvd_lcm_python uvdpy)
add_test(NAME python_bindings_roundtrip
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_roundtrip.py
                 ${PROJECT_SOURCE_DIR}/proto_lcm ${UVD_PYTHON_DIR} ${UVD_LCM_PYTHON_PARENT}
                 $<TARGET_FILE:lcm_roundtrip> ${CMAKE_CURRENT_BINARY_DIR}/python_roundtrip)
# Label python: it imports uvdpy, whose extension the sanitizer step cannot load (tests/python).
set_tests_properties(python_bindings_roundtrip PROPERTIES LABELS python)

if(UVD_LCM_JAR)
  # The jar holds every type, and Java computes the same bot_core.image_t fingerprint.
  add_test(NAME lcm_jar_has_every_type
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_jar.sh ${UVD_LCM_JAR} ${LCM_JAVA_JAR}
                   ${PROJECT_SOURCE_DIR}/proto_lcm)
  # ctest runs tests, it does not build them: make sure a plain build makes the jar.
  add_dependencies(lcm_types_test uvd_lcm_jar)
endif()

# Every program defaults to $LCM_DEFAULT_URL when it is set (a value no built-in default has):
# it prints it, and exits 0 (expect_output.sh checks both).
set(url_from_env "memq://from-lcm-default-url")
set(expect_output ${PROJECT_SOURCE_DIR}/tests/fixtures/expect_output.sh)
add_test(NAME lcm_default_url_uvdd COMMAND ${expect_output} ${url_from_env} $<TARGET_FILE:uvdd>
                                           --print-config)
add_test(NAME lcm_default_url_uvd COMMAND ${expect_output} ${url_from_env} $<TARGET_FILE:uvd>
                                          stream --help)
add_test(NAME lcm_default_url_uvd_sim COMMAND ${expect_output} ${url_from_env}
                                              $<TARGET_FILE:uvd-sim> rollout --print-config)
add_test(NAME lcm_default_url_client_example
         COMMAND ${expect_output} ${url_from_env} $<TARGET_FILE:uvd_client_example> --help)
# The check itself: the URL printed, then a crash, fails.
add_test(NAME lcm_default_url_check_fails_on_a_crash
         COMMAND ${expect_output} ${url_from_env} sh -c "echo $LCM_DEFAULT_URL; kill -SEGV $$")
set_tests_properties(lcm_default_url_check_fails_on_a_crash PROPERTIES WILL_FAIL TRUE)
set_tests_properties(lcm_default_url_uvdd lcm_default_url_uvd lcm_default_url_uvd_sim
                     lcm_default_url_client_example lcm_default_url_check_fails_on_a_crash
                     PROPERTIES ENVIRONMENT LCM_DEFAULT_URL=${url_from_env})
