# uvdd: the daemon. uvdd_lib holds everything but main() so tests can run it in-process.
add_library(uvdd_lib
  config.cpp
  daemon.cpp
  demo_recorder.cpp
  error_limiter.cpp
  index_ranges.cpp
  latency_stats.cpp
  library.cpp
  live_follower.cpp
  logging.cpp
  memory_budget.cpp
  outputs.cpp
  stream_processor.cpp
  subgoal_list.cpp
  task_store.cpp
  work_queue.cpp
)
uvd_layer_headers(uvdd_lib PUBLIC daemon/uvdd)
target_link_libraries(uvdd_lib
  PUBLIC uvd_core uvd_encode uvd_bus uvd_image_codec uvd_lcm_types uvd_options uvd_proto
         CLI11::CLI11 spdlog::spdlog fmt::fmt Threads::Threads)

add_executable(uvdd main.cpp)
target_link_libraries(uvdd PRIVATE uvdd_lib)
install(TARGETS uvdd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
