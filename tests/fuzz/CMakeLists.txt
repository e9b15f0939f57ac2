# Fuzz targets (README "Fuzzing"). Each target's source defines LLVMFuzzerTestOneInput:
#   fuzz_replay_<target>  (every build) replays corpus/<target> and regressions/<target> as a test
#   fuzz_<target>         (UVD_FUZZ, clang) the libFuzzer binary deploy/fuzz.sh runs
# fuzz_make_corpus regenerates the seed corpus: fuzz_make_corpus tests/fuzz/corpus
set(UVD_FUZZ_TARGETS frame_message frame_embedding_message control_message bot_core_image_message
                     image_decode npy_reader config_parser task_file client_outputs)
# What each target links: the daemon's harness, except the client side, which needs only the
# client library (so that the clang build of it stays small).
set(UVD_FUZZ_LINK_client_outputs uvd_client)

add_library(uvd_fuzz_support STATIC fuzz_inputs.cpp fuzz_daemon.cpp)
target_link_libraries(uvd_fuzz_support PUBLIC uvdd_lib uvd_io)

add_executable(fuzz_make_corpus make_corpus.cpp)
target_link_libraries(fuzz_make_corpus PRIVATE uvd_fuzz_support)

foreach(target ${UVD_FUZZ_TARGETS})
  set(link uvd_fuzz_support)
  if(DEFINED UVD_FUZZ_LINK_${target})
    set(link ${UVD_FUZZ_LINK_${target}})
  endif()
  add_executable(fuzz_replay_${target} ${target}.cpp replay_main.cpp)
  target_link_libraries(fuzz_replay_${target} PRIVATE ${link})
  add_test(NAME fuzz_replay_${target}
           COMMAND fuzz_replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  set_tests_properties(fuzz_replay_${target} PROPERTIES TIMEOUT 120)
  if(UVD_FUZZ)
    add_executable(fuzz_${target} ${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE ${link})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
