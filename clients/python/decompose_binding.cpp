/// @file uvdpy.decompose(). C-contiguous float32 or float64 arrays are read where they are
/// (an Eigen::Map over the array's buffer, no copy); other layouts are made C-contiguous first
/// (one copy); other dtypes are refused, as `uvd decompose --embeddings` refuses them.

#include "clients/python/decompose_binding.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/core/decompose.h"
#include "daemon/core/embeddings.h"
#include "daemon/core/subgoal_method.h"

namespace py = pybind11;

namespace uvd::python {
namespace {

py::array_t<std::int32_t> int32_array(const std::vector<int>& values) {
  py::array_t<std::int32_t> out(static_cast<py::ssize_t>(values.size()));
  std::int32_t* data = out.mutable_data();
  for (std::size_t i = 0; i < values.size(); ++i) data[i] = values[i];
  return out;
}

// The subgoals of the rows of `embeddings` (L x D, Scalar), without the GIL.
template <typename Scalar>
std::vector<int> select(const py::array& embeddings, const SubgoalMethod& method,
                        const DecomposeParams& params) {
  // Without forcecast: the same array when it is C-contiguous already, else a C-contiguous copy.
  const auto contiguous = py::array_t<Scalar, py::array::c_style>::ensure(embeddings);
  if (!contiguous) throw py::error_already_set();
  const Eigen::Map<const EmbeddingMatrix<Scalar>> view(contiguous.data(), contiguous.shape(0),
                                                       contiguous.shape(1));
  py::gil_scoped_release release;
  return select_subgoals(method, view, params);
}

py::object decompose(const py::array& embeddings, int min_interval, double gamma,
                     std::optional<int> window, bool normalize, const std::string& method_name) {
  SubgoalMethod method;
  try {
    method = parse_subgoal_method(method_name);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("method: ") + e.what());
  }
  if (embeddings.ndim() != 2) {
    throw py::value_error("embeddings: expected a 2-D array (frames, dims), got " +
                          std::to_string(embeddings.ndim()) + "-D");
  }
  DecomposeParams params;
  params.min_interval = min_interval;
  params.gamma = gamma;
  params.window = window;
  params.normalize = normalize;
  validate(params);  // std::invalid_argument naming the field: ValueError

  std::vector<int> subgoals;
  if (embeddings.dtype().is(py::dtype::of<float>())) {
    subgoals = select<float>(embeddings, method, params);
  } else if (embeddings.dtype().is(py::dtype::of<double>())) {
    subgoals = select<double>(embeddings, method, params);
  } else {
    throw py::value_error("embeddings: dtype " + py::str(embeddings.dtype()).cast<std::string>() +
                          " is not float32 or float64 (native byte order)");
  }
  const int frames = static_cast<int>(embeddings.shape(0));
  const py::object result = py::module_::import("uvdpy._core").attr("Decomposition");
  return result(int32_array(subgoals), int32_array(relabel(subgoals, frames)),
                int32_array(budgets(subgoals)));
}

}  // namespace

void bind_decompose(py::module_& module) {
  module.attr("Decomposition") =
      py::module_::import("collections")
          .attr("namedtuple")("Decomposition", "subgoals labels budgets");
  module.attr("Decomposition").attr("__module__") = "uvdpy";
  module.attr("Decomposition").attr("__doc__") =
      "decompose()'s result, int32 arrays: subgoals (frame indices, chronological, the last "
      "frame last), labels (per frame t, the index k of the first subgoal >= t, as uvd "
      "decompose --labels), budgets (B_k = g_k - g_{k-1}).";
  const DecomposeParams defaults;
  module.def("decompose", &decompose, py::arg("embeddings"), py::kw_only(),
             py::arg("min_interval") = defaults.min_interval, py::arg("gamma") = defaults.gamma,
             py::arg("window") = defaults.window, py::arg("normalize") = defaults.normalize,
             py::arg("method") = "uvd",
             R"doc(Subgoals of one demonstration, as `uvd decompose --embeddings` finds them.

embeddings: (frames, dims) float32 or float64 array; a C-contiguous one is read in place (no
copy), any other layout is copied once. method: uvd | final | equal:N | uniform:W |
random:N[:SEED]. window None looks at the whole prefix. Returns Decomposition(subgoals, labels,
budgets). Raises ValueError naming the argument for bad input (shape, dtype, a non-finite value,
parameters out of range). Runs without the GIL.)doc");
}

}  // namespace uvd::python
