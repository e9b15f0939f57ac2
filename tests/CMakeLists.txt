find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# Tests mirror the source tree by name (tests/uvdd tests daemon/uvdd, tests/lib clients/lib);
# shared fixtures are in tests/fixtures. Each folder adds its own test executables and is
# labelled by kind, so `ctest -L unit|daemon` picks them (the sanitizer step in .ci/run runs
# those two):
#   unit    one library or tool, in-process (core, io, encode, proto_lcm, the CLI, the replay
#           of the fuzz corpus and regressions, the layer table)
#   daemon  uvdd in-process over LCM memq:// (its parts, the client library against it)
#   sim     MuJoCo and EGL (slow)
#   e2e     real processes on real LCM in a network namespace
#   policy  the learned policy (libtorch): tests/policy, and e2e tests of it carry it as well
#   docs    README.md and docs/: links, the option reference against the programs, and shell
#           commands that lose an environment assignment
# Tests run by Debian's Python add the label `python`: those that need its torch (tests/encode)
# and those of the package uvdpy (tests/python), which the sanitizer step cannot load.
# The tests include their own headers as "tests/<folder>/x.h" (uvd_layer_headers in the top
# CMakeLists.txt); every other header through the libraries they link.
uvd_layer_root(tests tests_root)
include_directories(${tests_root})

function(add_test_folder folder label)
  add_subdirectory(${folder})
  set_property(DIRECTORY ${folder} PROPERTY LABELS ${label})
endfunction()

# Shared test fixtures (test media, the in-process daemon harness): libraries, no tests.
add_subdirectory(fixtures)

add_test_folder(layers unit)
add_test_folder(core unit)
add_test_folder(io unit)
add_test_folder(encode unit)
add_test_folder(report unit)
add_test_folder(options unit)
add_test_folder(proto_lcm unit)
add_test_folder(cli unit)
add_test_folder(python unit)
add_test_folder(fuzz unit)
add_test_folder(bus daemon)
add_test_folder(uvdd daemon)
add_test_folder(lib daemon)
add_test_folder(policy policy)
add_test_folder(sim sim)
add_test_folder(e2e e2e)
add_test_folder(deploy e2e)
add_test_folder(docs docs)
