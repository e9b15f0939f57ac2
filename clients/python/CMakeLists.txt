# uvdpy: the Python package of uvd (pybind11 over the core and the client library), assembled
# in build/python/uvdpy/ (PYTHONPATH=build/python):
#   __init__.py          this folder's uvdpy/__init__.py
#   _core.*.so           the extension (decompose, Client, read_task, the message types'
#                        checked decode()); no torch, no `lcm` module
#   msg/uvd, msg/bot_core the generated message types (proto_lcm, target uvd_lcm_python)
# Installed by `cmake --install` into PREFIX/${UVD_PYTHON_INSTALL_DIR}/uvdpy.
# The Python it is built for: Debian's, the one the tests run (/usr/bin/python3).
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python uvdpy is built for")
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)
# /usr/local/lib/python3.X/dist-packages is on Debian's sys.path: the default prefix needs no
# PYTHONPATH; another prefix P needs PYTHONPATH=P/lib/python3.X/dist-packages.
set(UVD_PYTHON_INSTALL_DIR
    lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
    CACHE STRING "Where `cmake --install` puts the Python package uvdpy, below the prefix")

# The static libraries it links go into a shared object: position-independent (uvd_client and
# what it needs already are, clients/lib).
set_target_properties(uvd_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# NO_EXTRAS: no LTO (minutes of linking for nothing measurable here) and no stripping.
pybind11_add_module(uvdpy_core NO_EXTRAS module.cpp client_binding.cpp decompose_binding.cpp
                               messages.cpp task_binding.cpp wire_check_binding.cpp)
uvd_layer_headers(uvdpy_core PRIVATE clients/python)
target_link_libraries(uvdpy_core PRIVATE uvd_client uvd_core)
set_target_properties(uvdpy_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${UVD_PYTHON_DIR}/uvdpy)

set(init_py ${UVD_PYTHON_DIR}/uvdpy/__init__.py)
add_custom_command(
  OUTPUT ${init_py}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/uvdpy/__init__.py ${init_py}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/uvdpy/__init__.py
  COMMENT "uvdpy/__init__.py"
  VERBATIM)
# `uvdpy`: the whole package in build/python (part of a plain build).
add_custom_target(uvdpy ALL DEPENDS ${init_py})
add_dependencies(uvdpy uvdpy_core uvd_lcm_python)

install(TARGETS uvdpy_core LIBRARY DESTINATION ${UVD_PYTHON_INSTALL_DIR}/uvdpy)
install(FILES uvdpy/__init__.py DESTINATION ${UVD_PYTHON_INSTALL_DIR}/uvdpy)
install(DIRECTORY ${UVD_PYTHON_DIR}/uvdpy/msg DESTINATION ${UVD_PYTHON_INSTALL_DIR}/uvdpy
        PATTERN __pycache__ EXCLUDE)
