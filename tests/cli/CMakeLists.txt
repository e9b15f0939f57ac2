add_executable(decompose_command_test decompose_command_test.cpp)
target_link_libraries(decompose_command_test PRIVATE uvd_io nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(decompose_command_test PRIVATE UVD_CLI="$<TARGET_FILE:uvd>")
add_dependencies(decompose_command_test uvd)
gtest_discover_tests(decompose_command_test DISCOVERY_TIMEOUT 30)

add_executable(tasks_export_test tasks_export_test.cpp)
target_link_libraries(tasks_export_test PRIVATE uvdd_lib uvd_io uvd_image_codec
                                                nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(tasks_export_test PRIVATE UVD_CLI="$<TARGET_FILE:uvd>")
add_dependencies(tasks_export_test uvd)
gtest_discover_tests(tasks_export_test DISCOVERY_TIMEOUT 30)

add_executable(batch_command_test batch_command_test.cpp)
target_link_libraries(batch_command_test PRIVATE uvd_test_media nlohmann_json::nlohmann_json
                                                 GTest::gtest_main)
target_compile_definitions(batch_command_test PRIVATE UVD_CLI="$<TARGET_FILE:uvd>")
add_dependencies(batch_command_test uvd)
gtest_discover_tests(batch_command_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

add_executable(decompose_outputs_test decompose_outputs_test.cpp)
target_link_libraries(decompose_outputs_test PRIVATE uvd_core uvd_io uvd_test_media
                                                     nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(decompose_outputs_test PRIVATE UVD_CLI="$<TARGET_FILE:uvd>")
add_dependencies(decompose_outputs_test uvd)
gtest_discover_tests(decompose_outputs_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
