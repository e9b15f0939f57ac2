#pragma once
/// @file uvdpy.Client: the C++ client (clients/lib) from Python, with no Python `lcm` module.

#include <pybind11/pybind11.h>

namespace uvd::python {

/// Adds Client, its enums (Role, Encoding, GoalMode, RewardMode) and ClientError to `module`.
void bind_client(pybind11::module_& module);

}  // namespace uvd::python
