#pragma once
/// @file uvdpy.read_task(): a stored task from uvdd's data directory as NumPy arrays, what
/// `uvd tasks export` writes to files.

#include <pybind11/pybind11.h>

namespace uvd::python {

/// Adds read_task(), default_data_dir() and the Task result type to `module`.
void bind_task(pybind11::module_& module);

}  // namespace uvd::python
