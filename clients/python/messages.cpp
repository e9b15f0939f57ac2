/// @file Decoding into the generated Python message types.

#include "clients/python/messages.h"

namespace py = pybind11;

namespace uvd::python {

py::object decode_message(const char* type, const std::string& bytes) {
  return py::module_::import("uvdpy.msg.uvd").attr(type).attr("decode")(py::bytes(bytes));
}

}  // namespace uvd::python
