add_library(uvd_core
  baselines.cpp
  decompose.cpp
  distance.cpp
  goal_relay.cpp
  retrieval.cpp
  subgoal_method.cpp
  reward.cpp
  synthetic.cpp
)
uvd_layer_headers(uvd_core PUBLIC daemon/core)
target_link_libraries(uvd_core PUBLIC Eigen3::Eigen)
# No FMA contraction: distances must not depend on the instruction set picked at run time.
target_compile_options(uvd_core PRIVATE -O3 -ffp-contract=off)
# The wide vector types are internal to distance.cpp; their ABI note does not apply.
set_source_files_properties(distance.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
