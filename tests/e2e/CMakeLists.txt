# End-to-end tests: real uvdd and uvd processes on real LCM, each run inside a private network
# namespace (netns_run.sh) with ttl=0.
set(NETNS_RUN ${CMAKE_CURRENT_SOURCE_DIR}/netns_run.sh)

add_executable(e2e_test e2e_test.cpp)
target_link_libraries(e2e_test PRIVATE uvdd_lib uvd_client uvd_io uvd_test_media
                                       nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(e2e_test PRIVATE UVDD_BIN="$<TARGET_FILE:uvdd>"
                                            UVD_BIN="$<TARGET_FILE:uvd>")
add_dependencies(e2e_test uvdd uvd)
# The emulator wraps both test discovery and every test run in the network namespace.
set_target_properties(e2e_test PROPERTIES CROSSCOMPILING_EMULATOR ${NETNS_RUN})
gtest_discover_tests(e2e_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)

# hardening_test: hostile and faulty input over the bus, one test per finding of the hardening
# issue. storage_edges_test: task storage at its edges (full disk, read-only data directory):
# each uvdd runs under `unshare -m` with its own tmpfs or read-only bind mount over the data
# directory (needs root). loss_test: datagram loss, lossy_relay between the clients and uvdd.
foreach(name hardening storage_edges loss fleet)
  add_executable(${name}_test ${name}_test.cpp)
  target_link_libraries(${name}_test PRIVATE uvd_client uvd_test_media GTest::gtest_main)
  target_compile_definitions(${name}_test PRIVATE UVDD_BIN="$<TARGET_FILE:uvdd>"
                                                  UVD_BIN="$<TARGET_FILE:uvd>")
  add_dependencies(${name}_test uvdd uvd)
  set_target_properties(${name}_test PROPERTIES CROSSCOMPILING_EMULATOR ${NETNS_RUN})
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
endforeach()
add_executable(lossy_relay lossy_relay.cpp)
target_link_libraries(lossy_relay PRIVATE uvd_proto CLI11::CLI11)
target_link_libraries(loss_test PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(loss_test PRIVATE LOSSY_RELAY_BIN="$<TARGET_FILE:lossy_relay>")
add_dependencies(loss_test lossy_relay)

# lcm-spy under xvfb-run: finds the project's types and decodes live traffic (screenshot in
# the build directory).
add_executable(xwd_to_png xwd_to_png.cpp)
target_link_libraries(xwd_to_png PRIVATE uvd_encode uvd_options)  # uvd_encode for its OpenCV
add_test(NAME lcm_spy_decodes_live_traffic
         COMMAND ${NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/lcm_spy_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR})
set_tests_properties(lcm_spy_decodes_live_traffic PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
add_dependencies(e2e_test xwd_to_png make_test_media uvd_lcm_jar)

# uvd view in headless Chromium: the page shows the frame, the subgoal and the curves of a live
# stream (and view_check fails on a viewer whose feed is cut); screenshots in the build directory.
add_executable(view_check view_check.cpp)
target_link_libraries(view_check PRIVATE uvd_encode uvd_options)  # uvd_encode for its OpenCV
add_dependencies(view_check uvdd uvd make_test_media)
add_test(NAME view_shows_live_stream_in_browser
         COMMAND ${NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/view_test.sh ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_BINARY_DIR})
set_tests_properties(view_shows_live_stream_in_browser PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)

# The learned policy: `uvd-policy run` on the bus and the in-process evaluator take the same
# actions (real uvdd, uvd-sim and uvd-policy processes; policy_parity_check reruns in-process).
add_executable(policy_parity_check policy_parity_check.cpp)
target_link_libraries(policy_parity_check PRIVATE uvd_policy nlohmann_json::nlohmann_json)
add_dependencies(policy_parity_check uvdd uvd-sim uvd-policy uvd-policy-run)
add_test(NAME policy_bus_same_actions_as_in_process
         COMMAND ${NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/policy_bus_test.sh ${CMAKE_BINARY_DIR}/bin
                 $<TARGET_FILE:policy_parity_check>)
set_tests_properties(policy_bus_same_actions_as_in_process PROPERTIES
  TIMEOUT 600 RUN_SERIAL TRUE LABELS policy
  FAIL_REGULAR_EXPRESSION "error:")

# PPO's rewards over the bus (uvdd's reward_t) equal the in-process ones, frame by frame.
add_test(NAME policy_rl_bus_rewards_equal_in_process
         COMMAND ${NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/rl_bus_rewards_test.sh
                 ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(policy_rl_bus_rewards_equal_in_process PROPERTIES
  TIMEOUT 600 RUN_SERIAL TRUE LABELS policy
  FAIL_REGULAR_EXPRESSION "error:")

# The replay recipe: a logged session's inputs, replayed into a fresh uvdd, give its outputs.
add_executable(replay_check replay_check.cpp)
target_link_libraries(replay_check PRIVATE uvd_proto uvd_lcm_types)
add_dependencies(replay_check uvdd uvd make_test_media)
add_test(NAME replayed_inputs_reproduce_subgoals_and_rewards
         COMMAND ${NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(replayed_inputs_reproduce_subgoals_and_rewards PROPERTIES
  TIMEOUT 300 RUN_SERIAL TRUE)

# The installed library: a project outside the tree builds against `cmake --install`'s prefix
# (find_package(uvd) and pkg-config) and runs against the installed uvdd.
add_test(NAME install_consumer_builds_and_runs_against_the_prefix
         COMMAND ${NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.sh
                 ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_consumer_builds_and_runs_against_the_prefix PROPERTIES
  TIMEOUT 600 RUN_SERIAL TRUE)

# Load benchmark (not part of ctest): see the header of bench_streams.cpp.
add_executable(bench_streams bench_streams.cpp)
target_link_libraries(bench_streams PRIVATE uvd_client uvd_bus uvd_test_media benchmark::benchmark)
target_compile_definitions(bench_streams PRIVATE UVDD_BIN="$<TARGET_FILE:uvdd>")
add_dependencies(bench_streams uvdd)
# Memory benchmark (not part of ctest), issue 23 finding 7: see the header of bench_memory.cpp.
add_executable(bench_memory bench_memory.cpp)
target_link_libraries(bench_memory PRIVATE uvd_client uvd_bus uvd_test_media CLI11::CLI11)
add_dependencies(bench_memory uvdd)

# The Python package uvdpy (clients/python) from one Python process against a live uvdd, beside
# a module named `uvd`; and the README's PyTorch example as written, on the CPU. Label python: Debian's
# Python and torch, and an extension the sanitizer step cannot load.
add_test(NAME python_decomposes_streams_and_follows
         COMMAND ${NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/python_live_test.sh ${CMAKE_BINARY_DIR}/bin
                 ${UVD_PYTHON_DIR} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_live_test.py)
add_test(NAME python_example_embeds_follows_and_trains
         COMMAND ${NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/python_live_test.sh ${CMAKE_BINARY_DIR}/bin
                 ${UVD_PYTHON_DIR} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_example_test.py
                 ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(python_decomposes_streams_and_follows python_example_embeds_follows_and_trains
                     PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE LABELS python)
# uvdpy.Client drops uvdd outputs whose counts exceed their bytes (issue 23, finding 12): real
# LCM datagrams from this Python process to its own Client, in the namespace (ttl=0).
add_test(NAME python_client_drops_hostile_outputs
         COMMAND ${NETNS_RUN} /usr/bin/python3
                 ${CMAKE_CURRENT_SOURCE_DIR}/python_client_hostile_test.py ${UVD_PYTHON_DIR})
set_tests_properties(python_client_drops_hostile_outputs PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE
                     LABELS python)

# `uvd decompose --lcm-log`: a logged live session (frames, embeddings, bot_core images)
# decomposed from the log gives the subgoals uvdd published live.
add_executable(lcm_log_tool lcm_log_tool.cpp)
target_link_libraries(lcm_log_tool PRIVATE uvd_proto uvd_lcm_types uvd_encode)  # uvd_encode for its OpenCV
add_dependencies(lcm_log_tool uvdd uvd make_test_media)
add_test(NAME decompose_lcm_log_gives_uvdd_live_subgoals
         COMMAND ${NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/decompose_lcm_log_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(decompose_lcm_log_gives_uvdd_live_subgoals PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
