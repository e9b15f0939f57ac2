#pragma once
/// @file The generated Python message types check what they decode: uvdpy.msg.uvd.<type>.decode
/// (and uvdpy.msg.bot_core.image_t.decode) runs the type's wire check (proto_lcm/wire_check.h,
/// every declared count against the bytes that follow, as the C++ bus does before every decode)
/// and the fingerprint first, and raises ValueError naming the message and the field. lcm-gen's
/// own decode() trusts the counts: a 59-byte task_t declaring 10^7 rows of dim 0 took it 43 s.

#include <pybind11/pybind11.h>

namespace uvd::python {

/// Replaces decode() of every message type that has a wire check by the checked one. Needs the
/// packages uvdpy.msg.uvd and uvdpy.msg.bot_core importable (uvdpy/__init__.py imports them
/// before the extension).
void check_generated_decoders();

}  // namespace uvd::python
