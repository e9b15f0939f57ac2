/// @file Checked decode() for the generated Python message types (see wire_check_binding.h).

#include "clients/python/wire_check_binding.h"

#include <cstdint>
#include <string>
#include <vector>

#include "bot_core/image_t.hpp"
#include "proto_lcm/wire_check.h"
#include "uvd/control_t.hpp"
#include "uvd/embedding_t.hpp"
#include "uvd/error_t.hpp"
#include "uvd/following_t.hpp"
#include "uvd/frame_embedding_t.hpp"
#include "uvd/frame_t.hpp"
#include "uvd/goal_t.hpp"
#include "uvd/sim_action_t.hpp"
#include "uvd/sim_observation_t.hpp"
#include "uvd/sim_state_t.hpp"
#include "uvd/status_t.hpp"
#include "uvd/subgoals_t.hpp"
#include "uvd/task_list_t.hpp"
#include "uvd/task_t.hpp"

namespace py = pybind11;

namespace uvd::python {
namespace {

using WireCheck = proto::WireProblem (*)(const std::uint8_t* data, std::size_t size);

// A message type sent on its own (the types only ever nested in one, image_data_t,
// stream_status_t, task_info_t, reward_t, image_metadata_t, have no check of their own: the
// check of the message holding them walks them).
struct CheckedType {
  const char* package;  // "uvd" or "bot_core"
  const char* name;     // "status_t"
  WireCheck check;
};

template <typename Message>
CheckedType checked(const char* package) {
  return {package, Message::getTypeName(), proto::WireCheckOf<Message>::problem};
}

// The bytes of `data`: a bytes-like object (bytes, bytearray, memoryview), or everything a
// file-like object's read() returns (one message: LCM messages carry no length of their own).
py::bytes message_bytes(const py::object& data) {
  const py::object source = py::hasattr(data, "read") ? data.attr("read")() : data;
  PyObject* bytes = PyBytes_FromObject(source.ptr());
  if (!bytes) throw py::error_already_set();
  return py::reinterpret_steal<py::bytes>(bytes);
}

// `generated` (lcm-gen's decode of `type`) behind the fingerprint and the wire check.
py::cpp_function checked_decode(const std::string& type, WireCheck check, py::object generated,
                                py::object fingerprint) {
  return py::cpp_function(
      [type, check, generated, fingerprint](const py::object& data) -> py::object {
        const py::bytes bytes = message_bytes(data);
        char* begin = nullptr;
        Py_ssize_t size = 0;
        if (PyBytes_AsStringAndSize(bytes.ptr(), &begin, &size) != 0) throw py::error_already_set();
        const std::string expected = fingerprint().cast<std::string>();
        if (static_cast<std::size_t>(size) < expected.size() ||
            std::string(begin, expected.size()) != expected)
          throw py::value_error("cannot decode a " + type +
                                ": the fingerprint (the first 8 bytes) is not " + type +
                                "'s: another type, or another version of it");
        if (const proto::WireProblem problem =
                check(reinterpret_cast<const std::uint8_t*>(begin), static_cast<std::size_t>(size)))
          throw py::value_error("cannot decode a " + type + ": " + *problem);
        // The check walks every field to the end of the message (fixed ones too), so the
        // generated decode never reads past it.
        return generated(bytes);
      },
      py::arg("data"),
      ("Decodes a " + type +
       " from bytes (or a file-like object, read to its end). Raises ValueError naming the "
       "field when a declared count or length does not fit the bytes, before decoding.")
          .c_str());
}

}  // namespace

void check_generated_decoders() {
  const std::vector<CheckedType> types = {checked<uvd::control_t>("uvd"),
                                          checked<uvd::embedding_t>("uvd"),
                                          checked<uvd::error_t>("uvd"),
                                          checked<uvd::following_t>("uvd"),
                                          checked<uvd::frame_embedding_t>("uvd"),
                                          checked<uvd::frame_t>("uvd"),
                                          checked<uvd::goal_t>("uvd"),
                                          checked<uvd::sim_action_t>("uvd"),
                                          checked<uvd::sim_observation_t>("uvd"),
                                          checked<uvd::sim_state_t>("uvd"),
                                          checked<uvd::status_t>("uvd"),
                                          checked<uvd::subgoals_t>("uvd"),
                                          checked<uvd::task_list_t>("uvd"),
                                          checked<uvd::task_t>("uvd"),
                                          checked<bot_core::image_t>("bot_core")};
  for (const CheckedType& t : types) {
    const std::string package = t.package;
    py::object type = py::module_::import(("uvdpy.msg." + package).c_str()).attr(t.name);
    type.attr("decode") =
        py::staticmethod(checked_decode(package + "." + t.name, t.check, type.attr("decode"),
                                        type.attr("_get_packed_fingerprint")));
  }
}

}  // namespace uvd::python
