# The learned goal-conditioned policy (libtorch C++ frontend), in two libraries:
#   uvd_policy_runtime  what a robot runs (`uvd-policy-run`): the policy and its model on disk,
#                       the step (wire image -> embedding -> action) and the process on the bus.
#                       No simulator: it links neither MuJoCo nor EGL.
#   uvd_policy          learning and in-process evaluation: the dataset format (reading,
#                       checking, importing `uvd batch` outputs), demonstrations, goal labels,
#                       the training set, training, rollouts in the kitchen and the table sweep.
#                       Links uvd_sim.
# Programs: uvd-policy (train, evaluate, run, table, rl, dataset) and uvd-policy-run (the same `run` alone,
# for the robot side: its direct dependencies are checked by the test policy_run_links_no_sim).
# Only policy.cpp, trainer.cpp and ppo.cpp include torch; every other file sees the torch-free policy.h.
find_package(Torch REQUIRED)
find_package(fmt REQUIRED)

add_library(uvd_policy_runtime
  policy.cpp
  policy_model.cpp
  policy_step.cpp
  policy_process.cpp
)
uvd_layer_headers(uvd_policy_runtime PUBLIC clients/policy)
target_link_libraries(uvd_policy_runtime
  PUBLIC uvd_core uvd_encode uvd_image_codec uvd_proto uvd_client Eigen3::Eigen
         nlohmann_json::nlohmann_json
  PRIVATE uvd_report fmt::fmt ${TORCH_LIBRARIES})

add_library(uvd_policy
  dataset_folder.cpp
  dataset_check.cpp
  dataset_import.cpp
  demo_dataset.cpp
  goal_labels.cpp
  proprio_entries.cpp
  training_set.cpp
  trainer.cpp
  rollout.cpp
  table_sweep.cpp
  rl_task.cpp
  rl_rewards.cpp
  rl_bus_rewards.cpp
  rl_reward_trace.cpp
  ordered_pipeline.cpp
  rl_envs.cpp
  ppo.cpp
  rl_run.cpp
  rl_checkpoint.cpp
)
uvd_layer_headers(uvd_policy PUBLIC clients/policy)  # the same root: one folder, one layer
target_link_libraries(uvd_policy
  PUBLIC uvd_policy_runtime uvd_core uvd_encode uvd_sim uvd_image_codec Eigen3::Eigen
         nlohmann_json::nlohmann_json
  PRIVATE uvd_io uvd_report fmt::fmt ${TORCH_LIBRARIES})

# The option table and `run`, shared by both programs.
add_library(uvd_policy_cli STATIC app/policy_options.cpp app/run_command.cpp)
target_link_libraries(uvd_policy_cli
  PUBLIC uvd_policy_runtime uvd_options uvd_proto uvd_bus CLI11::CLI11 fmt::fmt)

add_executable(uvd-policy
  app/main.cpp
  app/train_command.cpp
  app/evaluate_command.cpp
  app/table_command.cpp
  app/table_report.cpp
  app/dataset_command.cpp
  app/rl_command.cpp
  app/rl_report.cpp
)
target_link_libraries(uvd-policy PRIVATE uvd_policy_cli uvd_policy uvd_report uvd_term uvd_options uvd_proto CLI11::CLI11 fmt::fmt)

add_executable(uvd-policy-run app/run_main.cpp)
target_link_libraries(uvd-policy-run PRIVATE uvd_policy_cli)
install(TARGETS uvd-policy uvd-policy-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
