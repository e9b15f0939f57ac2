# Tests of uvd_options: the TOML writer/reader, the option-table machinery on a toy Config,
# --help-markdown, the last-resort handler; and every program's --print-config read back with
# --config.
foreach(name toml option_table help_markdown last_resort)
  add_executable(${name}_test ${name}_test.cpp)
  target_link_libraries(${name}_test PRIVATE uvd_options GTest::gtest_main)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 30)
endforeach()

add_test(NAME options_print_config_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/print_config_cli_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(options_print_config_cli PROPERTIES TIMEOUT 60)
