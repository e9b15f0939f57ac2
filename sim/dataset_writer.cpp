#include "sim/dataset_writer.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

#include "daemon/io/npy.h"

namespace uvd::sim {
namespace fs = std::filesystem;

VideoFormat parse_video_format(const std::string& text, const std::string& option) {
  if (text == "png") return VideoFormat::kPng;
  if (text == "mp4") return VideoFormat::kMp4;
  throw std::invalid_argument(option + ": '" + text + "' is not one of png, mp4");
}

nlohmann::json episode_meta(const Episode& episode) {
  nlohmann::json order = nlohmann::json::array();
  nlohmann::json steps = nlohmann::json::array();
  nlohmann::json by_name = nlohmann::json::object();
  for (std::size_t i = 0; i < episode.order.size(); ++i) {
    const std::string& name = subtask_name(episode.order[i]);
    order.push_back(name);
    const auto& c = episode.completion_steps[i];
    steps.push_back(c ? nlohmann::json(*c) : nlohmann::json(nullptr));
    by_name[name] = steps.back();
  }
  nlohmann::json failed = nlohmann::json::array();
  for (Subtask s : episode.failed) failed.push_back(subtask_name(s));
  const cv::Mat& first = episode.frames.front();
  return {{"task_order", order},
          {"seed", episode.seed},
          {"num_steps", episode.size()},
          {"completion_steps", steps},
          {"completion_by_subtask", by_name},
          {"success", episode.success()},
          {"expert_failed", failed},
          {"control_hz", kControlHz},
          {"image", {{"width", first.cols}, {"height", first.rows}, {"camera", "front"}}},
          {"action_fields", {"dx", "dy", "dz", "gripper"}},
          {"proprio_fields", proprio_fields()},
          {"object_state_fields", object_state_fields()},
          {"note",
           "frame t is the observation after t control steps; completion_steps[k] is "
           "the first frame showing task_order[k] done (ground truth, evaluation only)"}};
}

namespace {

template <typename Matrix>
void write_matrix(const fs::path& path, const Matrix& m) {
  io::write_npy(path.string(), m.data(),
                {static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())});
}

void write_frames(const Episode& episode, const fs::path& dir, VideoFormat format) {
  if (format == VideoFormat::kPng) {
    const fs::path frames = dir / "frames";
    fs::create_directories(frames);
    cv::Mat bgr;
    for (int t = 0; t < episode.size(); ++t) {
      char name[32];
      std::snprintf(name, sizeof(name), "%06d.png", t);
      cv::cvtColor(episode.frames[t], bgr, cv::COLOR_RGB2BGR);
      if (!cv::imwrite((frames / name).string(), bgr)) {
        throw std::runtime_error("cannot write " + (frames / name).string());
      }
    }
    return;
  }
  const fs::path video = dir / "video.mp4";
  const cv::Mat& first = episode.frames.front();
  cv::VideoWriter writer(video.string(), cv::CAP_FFMPEG,
                         cv::VideoWriter::fourcc('m', 'p', '4', 'v'), kControlHz, first.size());
  if (!writer.isOpened())
    throw std::runtime_error("cannot open " + video.string() + " for writing");
  cv::Mat bgr;
  for (const cv::Mat& frame : episode.frames) {
    cv::cvtColor(frame, bgr, cv::COLOR_RGB2BGR);
    writer.write(bgr);
  }
}

}  // namespace

void write_episode(const Episode& episode, const std::string& dir, VideoFormat format) {
  if (episode.frames.empty()) throw std::invalid_argument("write_episode: empty episode");
  const fs::path root(dir);
  fs::create_directories(root);
  write_frames(episode, root, format);
  write_matrix(root / "actions.npy", episode.actions);
  write_matrix(root / "proprio.npy", episode.proprio);
  write_matrix(root / "object_state.npy", episode.object_state);
  const fs::path meta = root / "meta.json";
  std::ofstream out(meta);
  out << episode_meta(episode).dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + meta.string());
}

}  // namespace uvd::sim
