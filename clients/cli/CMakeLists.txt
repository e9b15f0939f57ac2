add_library(uvd_cli_commands
  batch_command.cpp
  batch_manifest.cpp
  decompose_command.cpp
  embed_command.cpp
  frame_input.cpp
  preprocess_command.cpp
  subgoal_method.cpp
  synth_command.cpp
  bus_options.cpp
  control_commands.cpp
  monitor_command.cpp
  stream_command.cpp
  tasks_command.cpp
)
target_link_libraries(uvd_cli_commands PUBLIC uvd_core uvd_io uvd_encode uvd_report uvd_options CLI11::CLI11
  nlohmann_json::nlohmann_json)
target_link_libraries(uvd_cli_commands PUBLIC uvd_client PRIVATE uvd_term)

add_executable(uvd main.cpp)
target_link_libraries(uvd PRIVATE uvd_cli_commands)
install(TARGETS uvd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
