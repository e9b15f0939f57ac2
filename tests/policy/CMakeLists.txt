# Tests of the learned policy: goal labels, the MLP's interface and training, the model on disk,
# the table sweep (real libtorch), the dataset format (reading, checking; hand-written datasets
# of tests/policy/hand_dataset.h). One program, one file per source file.
add_executable(policy_test goal_labels_test.cpp policy_model_test.cpp table_sweep_test.cpp
                           dataset_check_test.cpp demo_dataset_test.cpp proprio_entries_test.cpp)
target_link_libraries(policy_test PRIVATE uvd_policy GTest::gtest_main)
gtest_discover_tests(policy_test DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)

# The step the policy process and the in-process evaluator share; what the policy process
# accepts from uvdd.
add_executable(policy_step_test policy_step_test.cpp)
target_link_libraries(policy_step_test PRIVATE uvd_policy_runtime GTest::gtest_main)
gtest_discover_tests(policy_step_test DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)
add_executable(policy_process_test policy_process_test.cpp)
target_link_libraries(policy_process_test PRIVATE uvd_policy_runtime GTest::gtest_main)
gtest_discover_tests(policy_process_test DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)
# The policy process against a real uvdd in-process over memq://.
add_executable(policy_process_daemon_test policy_process_daemon_test.cpp)
target_link_libraries(policy_process_daemon_test
  PRIVATE uvd_policy_runtime uvdd_lib uvd_test_media GTest::gtest_main)
gtest_discover_tests(policy_process_daemon_test DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)

# The robot-side policy process links no simulator: uvd-policy-run's direct dependencies
# (readelf -d NEEDED) hold no MuJoCo, EGL or GL.
add_test(NAME policy_run_links_no_sim
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_run_links.sh $<TARGET_FILE:uvd-policy-run>)
set_tests_properties(policy_run_links_no_sim PROPERTIES TIMEOUT 60)

# `uvd-policy run` refuses a model trained with another encoder (real model, memq://).
add_test(NAME policy_run_refuses_other_encoder
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_refuses_cli_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(policy_run_refuses_other_encoder PROPERTIES TIMEOUT 300)

# A policy trained on a few demonstrations of one subtask completes it from new initial states;
# an untrained one does not (real MuJoCo, EGL and libtorch; the slowest test, ~8 min).
add_test(NAME policy_learns
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/policy_learns_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(policy_learns PROPERTIES TIMEOUT 1800)

# `uvd-policy evaluate --start demo` starts from the demonstrations' own initial states.
add_test(NAME policy_evaluate_start_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/evaluate_start_cli_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(policy_evaluate_start_cli PROPERTIES TIMEOUT 300)

# `uvd-policy train` drops demonstrations that failed their task and refuses a dataset of them.
add_test(NAME policy_train_drops_failed_demos
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/train_drops_failed_cli_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(policy_train_drops_failed_demos PROPERTIES TIMEOUT 300)

# Idle steps left out of the training samples; the fixed PCA input projection.
# The environments of `uvd-policy rl` (MuJoCo, EGL): the ordered pipeline, physics threads.
add_executable(rl_envs_test rl_envs_test.cpp)
target_link_libraries(rl_envs_test PRIVATE uvd_policy GTest::gtest_main)
gtest_discover_tests(rl_envs_test DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)
add_executable(training_set_test training_set_test.cpp)
target_link_libraries(training_set_test PRIVATE uvd_policy GTest::gtest_main)
gtest_discover_tests(training_set_test DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)

# A lab's own dataset (NumPy and PNG, written by the test): `uvd-policy dataset check` clean and
# broken (each problem named, exit 3), `train` on it (no ground truth, oracle refused), `evaluate`
# refusing orders that are not the kitchen's.
add_test(NAME policy_dataset_check_and_train_own_data
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dataset_cli_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(policy_dataset_check_and_train_own_data PROPERTIES TIMEOUT 300)

# `uvd-policy dataset import` of a real `uvd batch run` output plus actions; train on the stored
# embeddings; another encoder's refused; an import with problems writes nothing.
add_test(NAME policy_dataset_import_batch_and_train
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dataset_import_cli_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(policy_dataset_import_batch_and_train PROPERTIES TIMEOUT 300)

add_test(NAME policy_train_output_agrees
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/train_output_cli_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(policy_train_output_agrees PROPERTIES TIMEOUT 300)

# `--subgoal-encoder`: UVD's subgoals from another encoder's embeddings (recorded in the card,
# followed by evaluate), the policy's input unchanged.
add_test(NAME policy_subgoal_encoder_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/subgoal_encoder_cli_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(policy_subgoal_encoder_cli PROPERTIES TIMEOUT 300)

# PPO with the UVD reward of one light-switch demonstration raises the greedy return of the
# network well above the untrained network's on the same initial states (real MuJoCo, EGL, the
# pixel encoder and libtorch; a few minutes on 2 cores).
add_test(NAME policy_rl_learns
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rl_learns_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(policy_rl_learns PROPERTIES TIMEOUT 900)
