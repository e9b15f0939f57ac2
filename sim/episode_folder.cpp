#include "sim/episode_folder.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <variant>

#include "daemon/encode/frame_source.h"
#include "daemon/io/npy.h"

namespace uvd::sim {
namespace fs = std::filesystem;
namespace key = episode_folder;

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
  return {{key::kTaskOrder, order},
          {key::kSeed, episode.seed},
          {key::kNumSteps, episode.size()},
          {key::kCompletionSteps, steps},
          {"completion_by_subtask", by_name},
          {key::kSuccess, episode.success()},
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
    const fs::path frames = dir / key::kFrames;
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
  const fs::path video = dir / key::kVideo;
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
  write_matrix(root / key::kActions, episode.actions);
  write_matrix(root / key::kProprio, episode.proprio);
  write_matrix(root / key::kObjectState, episode.object_state);
  const fs::path meta = root / key::kMeta;
  std::ofstream out(meta);
  out << episode_meta(episode).dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + meta.string());
}

namespace {

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

using FloatRows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

FloatRows read_matrix(const fs::path& path, int rows) {
  io::NpyEmbeddings m;
  try {
    m = io::read_embeddings_npy(path.string());
  } catch (const io::NpyError& e) {
    throw std::invalid_argument(e.what());
  }
  if (!std::holds_alternative<Embeddings>(m)) {
    throw std::invalid_argument(path.string() + ": expected float32");
  }
  FloatRows out = std::get<Embeddings>(m);
  if (out.rows() != rows) {
    throw std::invalid_argument(path.string() + ": " + std::to_string(out.rows()) +
                                " rows, but meta.json num_steps is " + std::to_string(rows));
  }
  return out;
}

std::vector<cv::Mat> read_frames(const fs::path& folder) {
  std::unique_ptr<encode::FrameSource> source;
  if (fs::is_directory(folder / key::kFrames)) {
    source = encode::open_frames_dir((folder / key::kFrames).string());
  } else if (fs::exists(folder / key::kVideo)) {
    source = encode::open_video((folder / key::kVideo).string());
  } else {
    throw std::invalid_argument(folder.string() + ": neither frames/ nor video.mp4");
  }
  std::vector<cv::Mat> frames;
  while (auto frame = source->next()) frames.push_back(frame->rgb);
  return frames;
}

}  // namespace

Episode read_episode(const std::string& dir) {
  const fs::path root(dir);
  const fs::path meta_path = root / key::kMeta;
  const nlohmann::json meta = read_json(meta_path);
  Episode episode;
  try {
    for (const std::string& name : meta.at(key::kTaskOrder).get<std::vector<std::string>>()) {
      episode.order.push_back(parse_subtask(name));
    }
    episode.seed = meta.at(key::kSeed).get<std::uint64_t>();
    for (const auto& c : meta.at(key::kCompletionSteps)) {
      episode.completion_steps.push_back(c.is_null() ? std::nullopt
                                                     : std::optional<int>(c.get<int>()));
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(meta_path.string() + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(meta_path.string() + ": " + key::kTaskOrder + ": " + e.what());
  }
  if (episode.completion_steps.size() != episode.order.size()) {
    throw std::invalid_argument(meta_path.string() + ": " + key::kCompletionSteps +
                                " has not one entry per subtask of " + key::kTaskOrder);
  }
  const int steps = meta.value(key::kNumSteps, 0);
  if (steps <= 0) {
    throw std::invalid_argument(meta_path.string() + ": num_steps must be > 0");
  }
  episode.frames = read_frames(root);
  if (static_cast<int>(episode.frames.size()) != steps) {
    throw std::invalid_argument(dir + ": " + std::to_string(episode.frames.size()) +
                                " frames, but meta.json num_steps is " + std::to_string(steps));
  }
  const FloatRows actions = read_matrix(root / key::kActions, steps);
  if (actions.cols() != Action::kSize) {
    throw std::invalid_argument((root / key::kActions).string() + ": " +
                                std::to_string(actions.cols()) + " columns, expected " +
                                std::to_string(Action::kSize));
  }
  episode.actions = actions;
  episode.proprio = read_matrix(root / key::kProprio, steps);
  episode.object_state = read_matrix(root / key::kObjectState, steps);
  return episode;
}

DatasetEntry dataset_entry(const Episode& episode, const std::string& folder) {
  return {folder, format_task_order(episode.order), episode.seed, episode.size(),
          episode.success()};
}

void write_dataset_index(const std::string& dir, const std::vector<DatasetEntry>& entries) {
  nlohmann::json index = nlohmann::json::array();
  for (const DatasetEntry& e : entries) {
    index.push_back({{key::kFolder, e.folder},
                     {key::kTaskOrder, e.task_order},
                     {key::kSeed, e.seed},
                     {key::kNumSteps, e.num_steps},
                     {key::kSuccess, e.success}});
  }
  const fs::path path = fs::path(dir) / key::kIndex;
  std::ofstream out(path);
  out << index.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::vector<DatasetEntry> read_dataset_index(const std::string& dir) {
  const fs::path path = fs::path(dir) / key::kIndex;
  const nlohmann::json index = read_json(path);
  if (!index.is_array() || index.empty()) {
    throw std::invalid_argument(path.string() + ": expected a non-empty list of episodes");
  }
  std::vector<DatasetEntry> entries;
  for (const auto& entry : index) {
    if (!entry.is_object() || !entry.contains(key::kFolder) || !entry[key::kFolder].is_string()) {
      throw std::invalid_argument(path.string() + ": an entry has no \"folder\"");
    }
    DatasetEntry e;
    e.folder = entry[key::kFolder].get<std::string>();
    try {
      e.task_order = entry.value(key::kTaskOrder, std::string());
      e.seed = entry.value(key::kSeed, std::uint64_t{0});
      e.num_steps = entry.value(key::kNumSteps, 0);
      e.success = entry.value(key::kSuccess, false);
    } catch (const nlohmann::json::exception& ex) {
      throw std::invalid_argument(path.string() + ": entry '" + e.folder + "': " + ex.what());
    }
    entries.push_back(std::move(e));
  }
  return entries;
}

}  // namespace uvd::sim
