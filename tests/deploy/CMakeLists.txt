# Tests of deploy/: the Slurm recipe on a real one-node Slurm started by the test (root, Debian
# slurm-wlm and munge), inside a private network namespace.
add_test(NAME slurm_array_equals_unsharded_run
         COMMAND ${PROJECT_SOURCE_DIR}/tests/e2e/netns_run.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_array_equals_unsharded_run PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# deploy/slurm/submit-table.sh: Table I as a job array (one task per cell) and its summary
# equal a local `uvd-policy table` of the same tiny configuration.
add_test(NAME slurm_table_array_equals_local_table
         COMMAND ${PROJECT_SOURCE_DIR}/tests/e2e/netns_run.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/slurm_table_test.sh ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_table_array_equals_local_table PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# deploy/k8s without a cluster: the Jobs parse as Indexed Jobs, and their commands run here as
# the pods would (one per index), giving a complete summary.
add_test(NAME k8s_jobs_parse_and_their_commands_cover_the_dataset
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/k8s_job_test.py ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(k8s_jobs_parse_and_their_commands_cover_the_dataset PROPERTIES TIMEOUT 300
                                                                                LABELS python)

# deploy/train_progress_encoder.py: a short VIP training on sim clips makes the distance to a
# clip's last frame fall along held-out clips more often than the untrained network (which
# fails the same check), uvd's TorchScript encoder matches torch, the shipped model loads.
add_test(NAME progress_encoder_learns_goal_distance
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/progress_encoder_test.sh ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(progress_encoder_learns_goal_distance PROPERTIES TIMEOUT 900 LABELS python)

# The 1 -> 2 shard scaling of `uvd batch` (not a ctest): bench_batch.sh BIN_DIR [EPISODES]

# deploy/import_mobilenet.py: nsfwjs's MobileNetV2 rebuilt in PyTorch equals nsfwjs's own forward
# pass on TensorFlow.js, and uvd's TorchScript encoder equals torch; weights mapped wrong fail.
# Writes build/models/mobilenet.pt (the quality table's MobileNetV2 row). The npm packages are
# deploy/install_deps.sh's (UVD_NPM_PREFIX); without them the test fails.
set(UVD_NPM_PREFIX "/opt/uvd-npm" CACHE PATH
    "Where deploy/install_deps.sh installed the npm packages (nsfwjs, @tensorflow/tfjs)")
add_test(NAME import_mobilenet_matches_tfjs_reference
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/import_mobilenet_test.sh ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${UVD_NPM_PREFIX})
set_tests_properties(import_mobilenet_matches_tfjs_reference PROPERTIES TIMEOUT 900 LABELS python)
