# Tests of the simulator: real MuJoCo physics, real EGL rendering (Mesa llvmpipe, surfaceless),
# real files and, for the end-to-end demo, real LCM between processes in a network namespace.
# One program (one GL context per process, shared by its tests), one file per source file.
add_executable(sim_test
  renderer_test.cpp
  kitchen_env_test.cpp
  expert_test.cpp
  episode_folder_test.cpp
  quality_test.cpp
  subtask_test.cpp
)
target_link_libraries(sim_test PRIVATE uvd_sim uvd_io GTest::gtest_main)
gtest_discover_tests(sim_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

add_test(NAME sim_dataset_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dataset_cli_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(sim_dataset_cli PROPERTIES TIMEOUT 300)

# The main-job demo, short version: a policy trained for a few steps, uvdd + sim record +
# `uvd-policy run` + rollout over LCM. The learned policy answers all 60 observations in time
# (a 5-step policy is not expected to complete anything); the demo exits 0 (expect_output.sh).
add_test(NAME sim_demo_short
         COMMAND ${PROJECT_SOURCE_DIR}/tests/fixtures/expect_output.sh
                 "0 action timeouts \\(held still\\), 0 goal timeouts.*policy process: 60 actions answered, 0 errors"
                 ${PROJECT_SOURCE_DIR}/tests/e2e/netns_run.sh
                 ${PROJECT_SOURCE_DIR}/deploy/demo_system.sh ${CMAKE_BINARY_DIR}/bin
                 ${CMAKE_CURRENT_BINARY_DIR}/demo_short --short)
set_tests_properties(sim_demo_short PROPERTIES
  TIMEOUT 300
  FAIL_REGULAR_EXPRESSION "NOT stored|error:")

add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE uvd_sim benchmark::benchmark)

add_test(NAME sim_render_and_generate_outputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/outputs_cli_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(sim_render_and_generate_outputs PROPERTIES TIMEOUT 300)
