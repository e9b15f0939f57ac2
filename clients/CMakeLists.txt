# term: terminal helpers shared by the command-line programs (uvd, uvd-sim).
add_subdirectory(term)
# lib: the client library robot stacks link.
add_subdirectory(lib)
# cli: the `uvd` command-line tool.
add_subdirectory(cli)
# policy: the learned goal-conditioned policy (libtorch) and `uvd-policy`.
add_subdirectory(policy)
# python: the Python package uvdpy (pybind11 over the core and the client library).
add_subdirectory(python)
