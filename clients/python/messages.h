#pragma once
/// @file C++ LCM messages to their Python types: a message is encoded by the C++ type and
/// decoded by the generated Python one (uvdpy.msg.uvd.<type>), so Python sees every field under
/// the names of the .lcm files, with no second list of them to keep in step.

#include <pybind11/pybind11.h>

#include <string>

namespace uvd::python {

/// The Python message of package uvd named `type` ("goal_t") decoded from `bytes`.
pybind11::object decode_message(const char* type, const std::string& bytes);

/// `message` (a C++ uvd.* type) as its Python type. Needs the GIL.
template <typename Message>
pybind11::object to_python(const Message& message) {
  std::string bytes(static_cast<std::size_t>(message.getEncodedSize()), '\0');
  message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return decode_message(Message::getTypeName(), bytes);
}

}  // namespace uvd::python
