#pragma once
/// @file uvdpy.decompose(): the subgoals of one demonstration in process, as `uvd decompose`.

#include <pybind11/pybind11.h>

namespace uvd::python {

/// Adds decompose() and the Decomposition result type to `module`.
void bind_decompose(pybind11::module_& module);

}  // namespace uvd::python
