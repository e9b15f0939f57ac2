/// @file uvdpy.Client over uvd::client::Client. Every call that waits (the wait_* and fetch_*
/// helpers, follow_task, finish_demo, handle) and every send runs without the GIL, so other
/// Python threads (a training loop, a data loader) go on meanwhile; a mutex keeps the C++
/// client, which is not thread-safe, to one caller at a time. Messages come back as the
/// generated Python types (uvdpy.msg.uvd.goal_t, ...).

#include "clients/python/client_binding.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "clients/lib/uvd_client.h"
#include "clients/python/messages.h"

namespace py = pybind11;

namespace uvd::python {
namespace {

using client::Client;
using client::ClientError;
using client::Encoding;
using client::GoalMode;
using client::RewardMode;
using client::Role;

// Seconds from Python as the client's milliseconds; ValueError naming `field` unless finite and
// at least `minimum`.
std::chrono::milliseconds milliseconds(const char* field, double seconds, double minimum) {
  if (!std::isfinite(seconds) || seconds < minimum || seconds > 1e9) {
    throw py::value_error(std::string(field) + ": must be a number of seconds in [" +
                          py::str(py::float_(minimum)).cast<std::string>() + ", 1e9], got " +
                          py::str(py::float_(seconds)).cast<std::string>());
  }
  return std::chrono::milliseconds(static_cast<std::int64_t>(std::llround(seconds * 1000)));
}

// An (H, W, 3) uint8 RGB image as a cv::Mat over the array's pixels (no copy); the array is
// made C-contiguous first if it is not. `keep` holds the array the Mat points into.
cv::Mat rgb_view(const char* field, const py::array& image, py::object& keep) {
  if (image.ndim() != 3 || image.shape(2) != 3 ||
      !image.dtype().is(py::dtype::of<std::uint8_t>())) {
    std::string shape;
    for (py::ssize_t i = 0; i < image.ndim(); ++i)
      shape += (i ? ", " : "") + std::to_string(image.shape(i));
    throw py::value_error(std::string(field) + ": expected an RGB image, a (height, width, 3) " +
                          "uint8 array, got shape (" + shape + ") of " +
                          py::str(image.dtype()).cast<std::string>());
  }
  if (image.shape(0) == 0 || image.shape(1) == 0)
    throw py::value_error(std::string(field) + ": the image is empty");
  const auto contiguous = py::array_t<std::uint8_t, py::array::c_style>::ensure(image);
  keep = contiguous;
  return cv::Mat(static_cast<int>(contiguous.shape(0)), static_cast<int>(contiguous.shape(1)),
                 CV_8UC3, const_cast<std::uint8_t*>(contiguous.data()));
}

// One embedding (any 1-D array or sequence of numbers) as floats.
std::vector<float> embedding_values(const py::object& values) {
  const auto array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!array) {
    PyErr_Clear();
    throw py::value_error("values: expected a 1-D array of numbers");
  }
  if (array.ndim() != 1)
    throw py::value_error("values: expected a 1-D array (dims), got " +
                          std::to_string(array.ndim()) + "-D");
  return std::vector<float>(array.data(), array.data() + array.size());
}

// The C++ client, one caller at a time, each call without the GIL.
class PyClient {
 public:
  PyClient(const std::optional<std::string>& lcm_url, const std::string& prefix) {
    client::ClientOptions options;
    if (lcm_url) options.lcm_url = *lcm_url;
    options.prefix = prefix;
    py::gil_scoped_release release;
    client_ = std::make_unique<Client>(options);
  }
  ~PyClient() {
    py::gil_scoped_release release;  // closing LCM may wait for its thread
    std::lock_guard<std::mutex> lock(mutex_);
    client_.reset();
  }

  /// f(client) without the GIL and under the mutex; exceptions reach Python with the GIL.
  template <typename F>
  auto run(F f) {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    return f(*client_);
  }

 private:
  std::mutex mutex_;
  std::unique_ptr<Client> client_;
};

// ClientError -> uvdpy.ClientError(RuntimeError), with .code (uvdd's error code, e.g.
// "unknown_task"; None for a timeout) and .error (the uvdpy.msg.uvd.error_t, or None).
void bind_client_error(py::module_& module) {
  // Never destroyed: the type lives as long as the interpreter, which outlives module objects.
  static py::object* type = new py::object(py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc("uvdpy.ClientError",
                                "uvdd refused what was sent (.code is uvdd's error code, .error "
                                "the uvdpy.msg.uvd.error_t), or a wait timed out (.code None)",
                                PyExc_RuntimeError, nullptr)));
  module.attr("ClientError") = *type;
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const ClientError& e) {
      py::object error = (*type)(e.what());
      error.attr("code") = e.error ? py::object(py::str(e.error->code)) : py::object(py::none());
      error.attr("error") = e.error ? to_python(*e.error) : py::object(py::none());
      PyErr_SetObject(type->ptr(), error.ptr());
    }
  });
}

void bind_enums(py::module_& module) {
  py::enum_<Role>(module, "Role", "What a frame is for")
      .value("DEMO", Role::kDemo, "part of a demo (between begin_demo and finish_demo)")
      .value("LIVE", Role::kLive, "a run-time observation: a goal and a reward come back")
      .value("EMBED_ONLY", Role::kEmbedOnly, "only embedded");
  py::enum_<Encoding>(module, "Encoding", "How send_frame encodes the image")
      .value("JPEG", Encoding::kJpeg)
      .value("PNG", Encoding::kPng)
      .value("RGB8", Encoding::kRgb8);
  py::enum_<GoalMode>(module, "GoalMode", "How a live stream picks its goal")
      .value("DEFAULT", GoalMode::kDefault, "uvdd's --goal-mode")
      .value("BUDGETED", GoalMode::kBudgeted)
      .value("DISTANCE", GoalMode::kDistance)
      .value("NEAREST", GoalMode::kNearest);
  py::enum_<RewardMode>(module, "RewardMode", "Which reward a live stream gets")
      .value("DEFAULT", RewardMode::kDefault, "uvdd's --reward-mode")
      .value("UVD", RewardMode::kUvd)
      .value("FINAL_GOAL", RewardMode::kFinalGoal);
}

}  // namespace

void bind_client(py::module_& module) {
  bind_client_error(module);
  bind_enums(module);
  using S = const std::string&;
  py::class_<PyClient>(module, "Client", R"doc(A connection to uvdd over LCM (the C++ client).

Client(lcm_url=None, prefix="UVD_"): lcm_url None is the default URL ($LCM_DEFAULT_URL, else
udpm://239.255.76.67:7667?ttl=0...). Timeouts are in seconds. Waits raise uvdpy.ClientError:
.code is uvdd's error code when it refused something, None when nothing arrived in time.
Blocking calls release the GIL; one call runs at a time per Client.)doc")
      .def(py::init<const std::optional<std::string>&, S>(), py::arg("lcm_url") = py::none(),
           py::arg("prefix") = proto::kDefaultPrefix)
      // Sending.
      .def(
          "begin_demo",
          [](PyClient& c, S stream, S episode) {
            c.run([&](Client& cl) { cl.begin_demo(stream, episode); });
          },
          py::arg("stream"), py::arg("episode"),
          "Starts recording demo `episode` (the future task id) on `stream`.")
      .def(
          "end_demo",
          [](PyClient& c, S stream, S episode, int num_frames) {
            c.run([&](Client& cl) { cl.end_demo(stream, episode, num_frames); });
          },
          py::arg("stream"), py::arg("episode"), py::arg("num_frames") = -1,
          "Ends the demo without waiting (prefer finish_demo).")
      .def(
          "send_frame",
          [](PyClient& c, S stream, S episode, int frame_index, Role role, const py::array& rgb,
             Encoding encoding, std::int64_t utime) {
            py::object keep;
            const cv::Mat image = rgb_view("rgb", rgb, keep);
            return c.run([&](Client& cl) {
              return cl.send_frame(stream, episode, frame_index, role, image, encoding, utime);
            });
          },
          py::arg("stream"), py::arg("episode"), py::arg("frame_index"), py::arg("role"),
          py::arg("rgb"), py::arg("encoding") = Encoding::kJpeg, py::arg("utime") = 0,
          "Sends one RGB frame, an (H, W, 3) uint8 array; utime 0 means now. Returns the utime.")
      .def(
          "send_embedding",
          [](PyClient& c, S stream, S episode, int frame_index, Role role, S encoder,
             const py::object& values, S encoder_name, std::int64_t utime) {
            const std::vector<float> v = embedding_values(values);
            return c.run([&](Client& cl) {
              return cl.send_embedding(stream, episode, frame_index, role, encoder, v, encoder_name,
                                       utime);
            });
          },
          py::arg("stream"), py::arg("episode"), py::arg("frame_index"), py::arg("role"),
          py::arg("encoder"), py::arg("values"), py::arg("encoder_name") = "", py::arg("utime") = 0,
          "Sends the embedding of one frame (a 1-D array) instead of the frame; `encoder` is "
          "the encoder's fingerprint. Returns the utime sent.")
      .def(
          "follow_task",
          [](PyClient& c, S stream, S task_id, GoalMode goal_mode, RewardMode reward_mode,
             double timeout, double resend_every) {
            const auto t = milliseconds("timeout", timeout, 0);
            const auto r = milliseconds("resend_every", resend_every, 0.001);
            return to_python(c.run([&](Client& cl) {
              return cl.follow_task(stream, task_id, goal_mode, reward_mode, t, r);
            }));
          },
          py::arg("stream"), py::arg("task_id"), py::arg("goal_mode") = GoalMode::kDefault,
          py::arg("reward_mode") = RewardMode::kDefault, py::arg("timeout") = 5.0,
          py::arg("resend_every") = 1.0,
          "Makes `stream` follow stored task `task_id` and waits for uvdd's confirmation "
          "(returns the following_t). Raises ClientError with uvdd's code if it refused "
          "(unknown_task, bad_task_id, ...): the stream then follows no task.")
      .def(
          "follow_images",
          [](PyClient& c, S stream, const std::vector<py::array>& images, RewardMode reward_mode,
             double timeout, double resend_every) {
            std::vector<py::object> keep(images.size());
            std::vector<cv::Mat> mats;
            for (std::size_t i = 0; i < images.size(); ++i)
              mats.push_back(
                  rgb_view(("images[" + std::to_string(i) + "]").c_str(), images[i], keep[i]));
            const auto t = milliseconds("timeout", timeout, 0);
            const auto r = milliseconds("resend_every", resend_every, 0.001);
            return to_python(c.run(
                [&](Client& cl) { return cl.follow_images(stream, mats, reward_mode, t, r); }));
          },
          py::arg("stream"), py::arg("images"), py::arg("reward_mode") = RewardMode::kDefault,
          py::arg("timeout") = 5.0, py::arg("resend_every") = 1.0,
          "Makes `stream` follow these RGB subgoal images, confirmed as follow_task.")
      .def(
          "reset", [](PyClient& c, S stream) { c.run([&](Client& cl) { cl.reset(stream); }); },
          py::arg("stream"), "Restarts the relay and rewards of `stream`.")
      .def(
          "delete_task",
          [](PyClient& c, S task_id) { c.run([&](Client& cl) { cl.delete_task(task_id); }); },
          py::arg("task_id"), "Deletes a stored task.")
      // Receiving.
      .def(
          "handle",
          [](PyClient& c, int ms) { return c.run([&](Client& cl) { return cl.handle(ms); }); },
          py::arg("timeout_ms"), "Dispatches incoming messages for up to timeout_ms.")
      .def(
          "wait_goal",
          [](PyClient& c, S stream, S episode, int frame_index, double timeout) {
            const auto t = milliseconds("timeout", timeout, 0);
            return to_python(
                c.run([&](Client& cl) { return cl.wait_goal(stream, episode, frame_index, t); }));
          },
          py::arg("stream"), py::arg("episode"), py::arg("frame_index"), py::arg("timeout") = 5.0,
          "The goal_t of one live frame (goal, distance, reward). Never one of another task than "
          "the one this client made the stream follow: that raises ClientError.")
      .def(
          "wait_final_subgoals",
          [](PyClient& c, S stream, S episode, double timeout) {
            const auto t = milliseconds("timeout", timeout, 0);
            return to_python(
                c.run([&](Client& cl) { return cl.wait_final_subgoals(stream, episode, t); }));
          },
          py::arg("stream"), py::arg("episode"), py::arg("timeout") = 30.0,
          "The final subgoals_t of a demo after end_demo (pages joined).")
      .def(
          "finish_demo",
          [](PyClient& c, S stream, S episode, int num_frames, double timeout,
             double resend_every) {
            const auto t = milliseconds("timeout", timeout, 0);
            const auto r = milliseconds("resend_every", resend_every, 0.001);
            return to_python(c.run(
                [&](Client& cl) { return cl.finish_demo(stream, episode, num_frames, t, r); }));
          },
          py::arg("stream"), py::arg("episode"), py::arg("num_frames"), py::arg("timeout") = 30.0,
          py::arg("resend_every") = 1.0,
          "Ends the demo and waits for its final subgoals_t (pages joined), sending END_DEMO "
          "again until it or a refusal arrives. Check .stored before following it.")
      .def(
          "fetch_task_subgoals",
          [](PyClient& c, S task_id, double timeout, double resend_every) {
            const auto t = milliseconds("timeout", timeout, 0);
            const auto r = milliseconds("resend_every", resend_every, 0.001);
            return to_python(
                c.run([&](Client& cl) { return cl.fetch_task_subgoals(task_id, t, r); }));
          },
          py::arg("task_id"), py::arg("timeout") = 5.0, py::arg("resend_every") = 1.0,
          "The subgoals_t of stored task `task_id` (GET_TASK, asked again until every page "
          "arrived). Raises ClientError (unknown_task, bad_task_id) or on timeout.")
      .def(
          "fetch_tasks",
          [](PyClient& c, double timeout, double resend_every) {
            const auto t = milliseconds("timeout", timeout, 0);
            const auto r = milliseconds("resend_every", resend_every, 0.001);
            return to_python(c.run([&](Client& cl) { return cl.fetch_tasks(t, r); }));
          },
          py::arg("timeout") = 5.0, py::arg("resend_every") = 1.0,
          "The task library, a task_list_t (LIST_TASKS, asked again until a whole list arrived).")
      .def(
          "wait_status",
          [](PyClient& c, double timeout) {
            const auto t = milliseconds("timeout", timeout, 0);
            return to_python(c.run([&](Client& cl) { return cl.wait_status(t); }));
          },
          py::arg("timeout") = 3.0, "The next status_t heartbeat of uvdd.");
}

}  // namespace uvd::python
