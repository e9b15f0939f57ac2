# Tests of the generated LCM types and the lcm-spy jar.
add_executable(lcm_types_test lcm_types_test.cpp)
target_link_libraries(lcm_types_test PRIVATE uvd_lcm_types GTest::gtest_main)
# lcm-gen's decode() reads its hash through a pointer GCC cannot follow once inlined here.
target_compile_options(lcm_types_test PRIVATE -Wno-maybe-uninitialized)
gtest_discover_tests(lcm_types_test DISCOVERY_TIMEOUT 30)

if(UVD_LCM_JAR)
  # The jar holds every type, and Java computes the same bot_core.image_t fingerprint.
  add_test(NAME lcm_jar_has_every_type
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_jar.sh ${UVD_LCM_JAR} ${LCM_JAVA_JAR}
                   ${PROJECT_SOURCE_DIR}/proto_lcm)
  # ctest runs tests, it does not build them: make sure a plain build makes the jar.
  add_dependencies(lcm_types_test uvd_lcm_jar)
endif()
