# uvd view's HTTP server: Debian's cpp-httplib (libcpp-httplib-dev), a compiled library whose
# pkg-config flags say which features it was built with.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(uvd_cli_commands
  batch_command.cpp
  batch_manifest.cpp
  decompose_command.cpp
  decompose_stats.cpp
  embed_command.cpp
  frame_input.cpp
  frame_selection.cpp
  lcm_log_input.cpp
  preprocess_command.cpp
  segment_files.cpp
  subgoal_method.cpp
  synth_command.cpp
  timecode.cpp
  bus_options.cpp
  control_commands.cpp
  monitor_command.cpp
  stream_command.cpp
  tasks_command.cpp
  view_command.cpp
  view_page.cpp
  view_state.cpp
)
# PUBLIC: what the headers of clients/cli include; the other libraries only its sources.
target_link_libraries(uvd_cli_commands
  PUBLIC uvd_core uvd_encode uvd_options uvd_client CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE uvd_io uvd_report uvd_term PkgConfig::HTTPLIB)
uvd_layer_headers(uvd_cli_commands PUBLIC clients/cli)

add_executable(uvd main.cpp)
target_link_libraries(uvd PRIVATE uvd_cli_commands)
install(TARGETS uvd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
