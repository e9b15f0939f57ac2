add_library(uvd_core
  baselines.cpp
  decompose.cpp
  goal_relay.cpp
  retrieval.cpp
  reward.cpp
  synthetic.cpp
)
target_include_directories(uvd_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uvd_core PUBLIC Eigen3::Eigen)
target_compile_options(uvd_core PRIVATE -O3)
