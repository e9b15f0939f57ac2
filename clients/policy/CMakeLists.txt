# uvd_policy: the learned goal-conditioned policy (libtorch C++ frontend), its training data
# and goal labels, training, the model on disk and in-process rollouts in the kitchen.
# uvd-policy: the command line (train, evaluate, run).
# Only policy.cpp and trainer.cpp include torch; every other file sees the torch-free policy.h.
find_package(Torch REQUIRED)
find_package(fmt REQUIRED)

add_library(uvd_policy
  demo_dataset.cpp
  goal_labels.cpp
  training_set.cpp
  policy.cpp
  trainer.cpp
  policy_model.cpp
  policy_step.cpp
  rollout.cpp
  table_sweep.cpp
)
uvd_layer_headers(uvd_policy PUBLIC clients/policy)
target_link_libraries(uvd_policy
  PUBLIC uvd_core uvd_encode uvd_sim uvd_image_codec Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE uvd_io uvd_report ${TORCH_LIBRARIES})

# uvd_policy_process: the policy as a process on the bus (LCM, the client library).
add_library(uvd_policy_process policy_process.cpp)
target_link_libraries(uvd_policy_process PUBLIC uvd_policy uvd_client PRIVATE fmt::fmt)

add_executable(uvd-policy
  app/main.cpp
  app/policy_options.cpp
  app/train_command.cpp
  app/evaluate_command.cpp
  app/run_command.cpp
  app/table_command.cpp
)
target_link_libraries(uvd-policy PRIVATE uvd_policy uvd_policy_process uvd_report uvd_term uvd_options uvd_proto CLI11::CLI11 fmt::fmt)
install(TARGETS uvd-policy RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
