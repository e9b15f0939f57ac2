/// @file The extension module uvdpy._core: uvd's core and client for Python (pybind11). The
/// package uvdpy (uvdpy/__init__.py) re-exports it beside its message types, uvdpy.msg, whose
/// decode() it makes check the bytes first.

#include <pybind11/pybind11.h>

#include "clients/python/client_binding.h"
#include "clients/python/decompose_binding.h"
#include "clients/python/task_binding.h"
#include "clients/python/wire_check_binding.h"

PYBIND11_MODULE(_core, module) {
  module.doc() = "uvd's decomposition and client (use the package uvdpy)";
  uvd::python::bind_decompose(module);
  uvd::python::bind_client(module);
  uvd::python::bind_task(module);
  uvd::python::check_generated_decoders();
}
