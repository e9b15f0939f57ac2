/// @file uvdpy.read_task(): the task file read and checked by proto::read_task_file (the reader
/// uvdd and `uvd tasks` use), its thumbnails decoded with the same limits as `uvd tasks export`.

#include "clients/python/task_binding.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "clients/python/messages.h"
#include "proto_lcm/ids.h"
#include "proto_lcm/image_codec.h"
#include "proto_lcm/task_file.h"

namespace py = pybind11;

namespace uvd::python {
namespace {

py::array_t<std::int32_t> int32_array(const std::vector<std::int32_t>& values) {
  py::array_t<std::int32_t> out(static_cast<py::ssize_t>(values.size()));
  if (!values.empty()) std::memcpy(out.mutable_data(), values.data(), values.size() * 4);
  return out;
}

py::object rgb_array(const cv::Mat& rgb) {
  py::array_t<std::uint8_t> out({rgb.rows, rgb.cols, 3});
  for (int y = 0; y < rgb.rows; ++y)
    std::memcpy(out.mutable_data(y), rgb.ptr(y), static_cast<std::size_t>(rgb.cols) * 3);
  return out;
}

py::object read_task(const std::string& task_id, const std::optional<std::string>& data_dir) {
  if (auto problem = proto::task_id_problem(task_id)) throw py::value_error("task_id: " + *problem);
  const std::string dir = data_dir ? *data_dir : proto::default_data_dir();
  const std::filesystem::path file =
      std::filesystem::path(dir) / proto::kTasksSubdir / (task_id + proto::kTaskFileExtension);
  if (!std::filesystem::exists(file)) {
    throw py::value_error("task '" + task_id + "': no " + file.string() + " (is data_dir " + dir +
                          " uvdd's --data-dir?)");
  }
  uvd::task_t t;
  try {
    t = proto::read_task_file(file.string());
  } catch (const proto::TaskFileError& e) {
    throw py::value_error(e.what());
  }
  py::array_t<float> embeddings({t.num_frames, t.dim});
  for (int i = 0; i < t.num_frames; ++i)
    std::memcpy(embeddings.mutable_data(i), t.embeddings[i].data(),
                static_cast<std::size_t>(t.dim) * sizeof(float));
  proto::DecodeLimits limits;
  limits.max_pixels = proto::kMaxThumbnailPixels;
  py::list thumbnails;
  for (int k = 0; k < t.num_subgoals; ++k) {
    if (t.thumbnails[k].size == 0) {  // the demo was sent as embeddings: no images
      thumbnails.append(py::none());
      continue;
    }
    try {
      thumbnails.append(rgb_array(proto::decode(t.thumbnails[k], limits)));
    } catch (const std::exception& e) {
      throw py::value_error("task '" + task_id + "': thumbnails[" + std::to_string(k) +
                            "]: " + e.what());
    }
  }
  std::vector<std::int32_t> subgoal_frames;
  for (const int row : t.subgoals) subgoal_frames.push_back(t.frame_indices[row]);
  const py::object task = py::module_::import("uvdpy._core").attr("Task");
  return task(t.id, t.encoder, embeddings, int32_array(t.labels), int32_array(t.frame_indices),
              int32_array(t.subgoals), int32_array(subgoal_frames), int32_array(t.budgets),
              int32_array(t.missing_frames), thumbnails, to_python(t));
}

}  // namespace

void bind_task(py::module_& module) {
  module.attr("Task") = py::module_::import("collections")
                            .attr("namedtuple")("Task",
                                                "id encoder embeddings labels frame_indices "
                                                "subgoals subgoal_frames budgets missing_frames "
                                                "thumbnails record");
  module.attr("Task").attr("__module__") = "uvdpy";
  module.attr("Task").attr("__doc__") =
      "read_task()'s result: embeddings (frames, dim) float32, labels, frame_indices, subgoals "
      "(rows), subgoal_frames, budgets, missing_frames (int32 arrays), thumbnails (one (H, W, 3) "
      "uint8 RGB array per subgoal, None where the demo was sent as embeddings) and record, the "
      "whole uvdpy.msg.uvd.task_t. The arrays are what `uvd tasks export` writes.";
  module.def("default_data_dir", &proto::default_data_dir,
             "uvdd's default --data-dir ($XDG_DATA_HOME/uvd, else ~/.local/share/uvd).");
  module.def("read_task", &read_task, py::arg("task_id"), py::arg("data_dir") = py::none(),
             R"doc(Stored task `task_id` from uvdd's data directory (default_data_dir() when
data_dir is None), as a Task. Raises ValueError naming the file for a missing or invalid task.)doc");
}

}  // namespace uvd::python
