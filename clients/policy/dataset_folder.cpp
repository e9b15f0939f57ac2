#include "clients/policy/dataset_folder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <variant>

#include "daemon/encode/frame_source.h"
#include "daemon/io/npy.h"
#include "sim/episode_folder.h"

namespace uvd::policy {
namespace fs = std::filesystem;
namespace key = sim::episode_folder;
namespace files = dataset_files;

std::string DatasetProblem::text() const {
  std::string where = episode;
  if (!file.empty()) where += (where.empty() ? "" : "/") + file;
  return where.empty() ? reason : where + ": " + reason;
}

namespace {

// The files whose presence makes a subfolder an episode (without index.json).
bool holds_episode_files(const fs::path& folder) {
  for (const char* name :
       {key::kActions, key::kProprio, key::kFrames, key::kVideo, files::kEmbeddings}) {
    if (fs::exists(folder / name)) return true;
  }
  return false;
}

// `message` less the leading "PATH: " of the file it names (the problem names it already).
std::string without_path(const std::string& message, const std::string& path) {
  const std::string prefix = path + ": ";
  const auto at = message.find(prefix);
  return at == std::string::npos ? message : message.substr(at + prefix.size());
}

}  // namespace

std::vector<std::string> list_episodes(const std::string& dir,
                                       std::vector<DatasetProblem>& problems) {
  if (!fs::is_directory(dir)) throw std::invalid_argument(dir + ": not a folder");
  std::vector<std::string> folders;
  if (fs::exists(fs::path(dir) / key::kIndex)) {
    std::vector<sim::DatasetEntry> index;
    try {
      index = sim::read_dataset_index(dir);
    } catch (const std::invalid_argument& e) {
      problems.push_back(
          {"", key::kIndex, without_path(e.what(), (fs::path(dir) / key::kIndex).string())});
      return folders;
    }
    for (const sim::DatasetEntry& entry : index) {
      if (fs::is_directory(fs::path(dir) / entry.folder)) {
        folders.push_back(entry.folder);
      } else {
        problems.push_back({entry.folder, "", "listed in index.json, but there is no such folder"});
      }
    }
    return folders;
  }
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && name.front() != '.' && holds_episode_files(entry.path()))
      folders.push_back(name);
  }
  std::sort(folders.begin(), folders.end(), encode::natural_less);
  if (folders.empty()) {
    problems.push_back({"", "",
                        "no episode folders: no index.json, and no subfolder holds actions.npy, "
                        "proprio.npy, frames/, video.mp4 or embeddings.npy"});
  }
  return folders;
}

namespace {

using Problem = std::function<void(const std::string& file, const std::string& reason)>;

// A T x N float32 or float64 .npy of the episode, as float32; nullopt (and a problem) if it is
// missing, unreadable, not 2-D, of another dtype or empty. NaN or infinite values are a problem
// too, but the array is returned (its size still checks the others').
std::optional<FrameMatrix> read_array(const fs::path& root, const char* name,
                                      const Problem& problem) {
  const fs::path path = root / name;
  if (!fs::exists(path)) {
    problem(name, "missing");
    return std::nullopt;
  }
  io::NpyEmbeddings read;
  try {
    read = io::read_embeddings_npy(path.string());
  } catch (const io::NpyError& e) {
    problem(name, without_path(e.what(), path.string()));
    return std::nullopt;
  }
  FrameMatrix m = std::holds_alternative<Embeddings>(read)
                      ? std::get<Embeddings>(read)
                      : FrameMatrix(std::get<EmbeddingsD>(read).cast<float>());
  if (m.rows() == 0 || m.cols() == 0) {
    problem(name, fmt::format("shape ({}, {}) is empty", m.rows(), m.cols()));
    return std::nullopt;
  }
  Eigen::Index bad = 0, first_row = -1, first_col = -1;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (std::isfinite(m(r, c))) continue;
      if (bad++ == 0) {
        first_row = r;
        first_col = c;
      }
    }
  }
  if (bad > 0) {
    // Still returned: its size serves the other checks.
    problem(name, fmt::format("{} value(s) NaN or infinite (as float32), the first at row {}, "
                              "column {}",
                              bad, first_row, first_col));
  }
  return m;
}

// What the row counts are checked against: actions.npy's, else proprio.npy's.
struct Steps {
  int count = 0;          // 0: neither could be read
  const char* from = "";  // the file it comes from
};

void check_rows(const char* name, Eigen::Index rows, const Steps& steps, const Problem& problem) {
  if (steps.count > 0 && rows != steps.count)
    problem(name, fmt::format("{} rows, but {} has {}", rows, steps.from, steps.count));
}

// The task order: a list of names or "a,b,c".
std::optional<std::vector<std::string>> parse_order(const nlohmann::json& value) {
  std::vector<std::string> order;
  if (value.is_string()) {
    const std::string text = value.get<std::string>();
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t comma = std::min(text.find(',', start), text.size());
      order.push_back(text.substr(start, comma - start));
      start = comma + 1;
    }
  } else if (value.is_array()) {
    for (const auto& name : value) {
      if (!name.is_string()) return std::nullopt;
      order.push_back(name.get<std::string>());
    }
  } else {
    return std::nullopt;
  }
  for (const std::string& name : order) {
    if (name.empty()) return std::nullopt;
  }
  return order;
}

struct MetaChecks {
  std::optional<int> num_steps;
};

MetaChecks read_meta(DatasetEpisode& ep, const fs::path& root, const Problem& problem) {
  MetaChecks checks;
  const fs::path path = root / key::kMeta;
  if (!fs::exists(path)) return checks;
  std::ifstream in(path);
  nlohmann::json meta;
  try {
    if (!in) throw std::runtime_error("cannot open");
    meta = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    problem(key::kMeta, fmt::format("not valid JSON ({})", e.what()));
    return checks;
  }
  if (!meta.is_object()) {
    problem(key::kMeta, "not a JSON object");
    return checks;
  }
  const auto field = [&](const char* name, const std::string& reason) {
    problem(key::kMeta, fmt::format("{}: {}", name, reason));
  };
  if (meta.contains(key::kTaskOrder)) {
    if (auto order = parse_order(meta[key::kTaskOrder])) {
      ep.order = *order;
    } else {
      field(key::kTaskOrder, "expected a list of names or \"a,b,c\" (no empty name)");
    }
  } else if (meta.contains(files::kTask)) {
    if (meta[files::kTask].is_string() && !meta[files::kTask].get<std::string>().empty()) {
      ep.order = {meta[files::kTask].get<std::string>()};
    } else {
      field(files::kTask, "expected a non-empty name");
    }
  }
  if (meta.contains(key::kSeed)) {
    if (meta[key::kSeed].is_number_unsigned()) {
      ep.seed = meta[key::kSeed].get<std::uint64_t>();
    } else {
      field(key::kSeed, "expected an integer >= 0");
    }
  }
  if (meta.contains(files::kFps)) {
    const auto& fps = meta[files::kFps];
    if (fps.is_number() && std::isfinite(fps.get<double>()) && fps.get<double>() > 0) {
      ep.fps = fps.get<double>();
    } else {
      field(files::kFps, "expected a number > 0");
    }
  }
  if (meta.contains(key::kNumSteps)) {
    const auto& n = meta[key::kNumSteps];
    if (n.is_number_integer() && n.get<std::int64_t>() > 0 &&
        n.get<std::int64_t>() <= std::numeric_limits<int>::max()) {
      checks.num_steps = n.get<int>();
    } else {
      field(key::kNumSteps, "expected an integer > 0");
    }
  }
  if (meta.contains(files::kImage)) {
    const auto& image = meta[files::kImage];
    const auto side = [&](const char* name) {
      return image.is_object() && image.contains(name) && image[name].is_number_integer() &&
             image[name].get<std::int64_t>() > 0 && image[name].get<std::int64_t>() <= 1 << 16;
    };
    if (side("width") && side("height")) {
      ep.width = image["width"].get<int>();
      ep.height = image["height"].get<int>();
    } else {
      field(files::kImage, "expected {\"width\": W, \"height\": H} with W, H in [1, 65536]");
    }
  }
  if (meta.contains(key::kCompletionSteps)) {
    const auto& steps = meta[key::kCompletionSteps];
    std::vector<std::optional<int>> completion;
    bool ok = steps.is_array();
    for (const auto& c : ok ? steps : nlohmann::json::array()) {
      if (c.is_null()) {
        completion.push_back(std::nullopt);
      } else if (c.is_number_integer() && c.get<std::int64_t>() >= 0 &&
                 c.get<std::int64_t>() <= std::numeric_limits<int>::max()) {
        completion.push_back(c.get<int>());
      } else {
        ok = false;
      }
    }
    if (!ok) {
      field(key::kCompletionSteps, "expected a list of frame indices (>= 0) or null");
    } else if (completion.size() != ep.order.size()) {
      field(key::kCompletionSteps, fmt::format("{} entries, but task_order has {} subtasks",
                                               completion.size(), ep.order.size()));
    } else {
      ep.completion_steps = std::move(completion);
    }
  }
  return checks;
}

void read_embeddings(DatasetEpisode& ep, const fs::path& root, const Problem& problem) {
  std::optional<FrameMatrix> values = read_array(root, files::kEmbeddings, problem);
  const fs::path meta_path = root / files::kEmbeddingsMeta;
  if (!fs::exists(meta_path)) {
    problem(files::kEmbeddingsMeta,
            "missing: embeddings.npy needs the identity of the encoder that made it "
            "({\"encoder\": {\"name\", \"fingerprint\"}}, as uvd batch run writes it)");
    return;
  }
  std::ifstream in(meta_path);
  nlohmann::json meta;
  try {
    if (!in) throw std::runtime_error("cannot open");
    meta = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    problem(files::kEmbeddingsMeta, fmt::format("not valid JSON ({})", e.what()));
    return;
  }
  const nlohmann::json encoder =
      meta.is_object() ? meta.value("encoder", nlohmann::json()) : nlohmann::json();
  if (!encoder.is_object() || !encoder.contains("fingerprint") ||
      !encoder["fingerprint"].is_string() || !encoder.contains("name") ||
      !encoder["name"].is_string()) {
    problem(files::kEmbeddingsMeta, "encoder: expected {\"name\": ..., \"fingerprint\": ...}");
    return;
  }
  if (!values) return;
  if (encoder.contains("dim") && !(encoder["dim"].is_number_integer() &&
                                   encoder["dim"].get<std::int64_t>() == values->cols())) {
    problem(files::kEmbeddingsMeta,
            fmt::format("encoder.dim is {}, but embeddings.npy has {} columns",
                        encoder["dim"].dump(), values->cols()));
    return;
  }
  ep.embeddings = StoredEmbeddings{std::move(*values), encoder["name"].get<std::string>(),
                                   encoder["fingerprint"].get<std::string>()};
}

// The frames (frames/ or video.mp4), read as `reading` asks.
void read_frames(DatasetEpisode& ep, const fs::path& root, FrameReading reading, const Steps& steps,
                 const Problem& problem) {
  std::unique_ptr<encode::FrameSource> source;
  const std::string name = fs::is_directory(root / key::kFrames) ? key::kFrames : key::kVideo;
  const fs::path path = root / name;
  if (name == key::kVideo && !fs::exists(path)) {
    if (!ep.embeddings && !fs::exists(root / files::kEmbeddings))
      problem("", "no frames: neither frames/ (NNNNNN.png or .jpg), video.mp4 nor embeddings.npy");
    return;
  }
  ep.frames_source = name == key::kFrames ? "frames/" : key::kVideo;
  // Messages name the file below the episode folder ("frames/000003.png: ...").
  const auto reason = [&](const std::string& message) {
    std::string text = without_path(message, path.string());
    const std::string below = root.string() + "/";
    for (auto at = text.find(below); at != std::string::npos; at = text.find(below))
      text.erase(at, below.size());
    return text;
  };
  int count = 0;
  cv::Size first;
  bool reported_size = false;
  try {
    source = name == key::kFrames ? encode::open_frames_dir(path.string())
                                  : encode::open_video(path.string());
    while (auto frame = source->next()) {
      if (count == 0) first = frame->rgb.size();
      if (frame->rgb.size() != first && !reported_size) {
        problem(ep.frames_source,
                fmt::format("frame {} is {}x{}, but frame 0 is {}x{}", count, frame->rgb.cols,
                            frame->rgb.rows, first.width, first.height));
        reported_size = true;
      }
      if (reading == FrameReading::kKeep) ep.frames.push_back(frame->rgb);
      ++count;
      if (reading == FrameReading::kSize) break;
    }
  } catch (const proto::DecodeError& e) {
    problem(ep.frames_source, reason(e.what()));
    return;
  }
  if (count == 0) {
    problem(ep.frames_source, "no frame could be decoded");
    return;
  }
  if (ep.width == 0) {
    ep.width = first.width;
    ep.height = first.height;
  }
  if (!ep.fps && source->fps() && name == key::kVideo) ep.fps = source->fps();
  if (reading == FrameReading::kSize) return;
  ep.frame_count = count;
  if (steps.count > 0 && count != steps.count) {
    problem(ep.frames_source,
            fmt::format("{} frames, but {} has {} rows", count, steps.from, steps.count));
  }
}

}  // namespace

DatasetEpisode read_dataset_episode(const std::string& dir, const std::string& folder,
                                    FrameReading frames, std::vector<DatasetProblem>& problems,
                                    const std::string& embedded_with) {
  DatasetEpisode ep;
  ep.folder = folder;
  const fs::path root = fs::path(dir) / folder;
  ep.path = root.string();
  const Problem problem = [&](const std::string& file, const std::string& reason) {
    problems.push_back({folder, file, reason});
  };
  const MetaChecks meta = read_meta(ep, root, problem);
  const std::optional<FrameMatrix> actions = read_array(root, key::kActions, problem);
  const std::optional<FrameMatrix> proprio = read_array(root, key::kProprio, problem);
  Steps steps;
  if (actions) {
    ep.actions = *actions;
    steps = {static_cast<int>(actions->rows()), key::kActions};
  } else if (proprio) {
    steps = {static_cast<int>(proprio->rows()), key::kProprio};
  }
  ep.steps = steps.count;
  if (proprio) {
    ep.proprio = *proprio;
    if (actions) check_rows(key::kProprio, ep.proprio.rows(), steps, problem);
  }
  if (fs::exists(root / key::kObjectState)) {
    if (const auto state = read_array(root, key::kObjectState, problem))
      check_rows(key::kObjectState, state->rows(), steps, problem);
  }
  if (fs::exists(root / files::kEmbeddings)) {
    read_embeddings(ep, root, problem);
    if (ep.embeddings) check_rows(files::kEmbeddings, ep.embeddings->values.rows(), steps, problem);
  }
  const bool embedded =
      ep.embeddings && !embedded_with.empty() && ep.embeddings->fingerprint == embedded_with;
  read_frames(ep, root, embedded ? FrameReading::kSize : frames, steps, problem);
  if (meta.num_steps && steps.count > 0 && *meta.num_steps != steps.count) {
    problem(key::kMeta, fmt::format("num_steps is {}, but {} has {} rows", *meta.num_steps,
                                    steps.from, steps.count));
  }
  if (ep.completion_steps && steps.count > 0) {
    for (std::size_t k = 0; k < ep.completion_steps->size(); ++k) {
      const auto& c = (*ep.completion_steps)[k];
      if (c && *c >= steps.count) {
        problem(key::kMeta, fmt::format("completion_steps[{}] is {}, past the last frame ({})", k,
                                        *c, steps.count - 1));
      }
    }
  }
  return ep;
}

void compare_episodes(const DatasetEpisode& first, const DatasetEpisode& episode,
                      std::vector<DatasetProblem>& problems) {
  const auto columns = [&](const char* name, const FrameMatrix& a, const FrameMatrix& b) {
    if (a.size() > 0 && b.size() > 0 && a.cols() != b.cols()) {
      problems.push_back(
          {episode.folder, name,
           fmt::format("{} columns, but {}/{} has {}", b.cols(), first.folder, name, a.cols())});
    }
  };
  columns(key::kActions, first.actions, episode.actions);
  columns(key::kProprio, first.proprio, episode.proprio);
}

void throw_if_problems(const std::string& option, const std::string& dir,
                       const std::vector<DatasetProblem>& problems) {
  if (problems.empty()) return;
  std::string text = fmt::format("{}: {}: {} problem{}:", option, dir, problems.size(),
                                 problems.size() == 1 ? "" : "s");
  for (const DatasetProblem& p : problems) text += "\n  " + p.text();
  text += fmt::format("\n(`uvd-policy dataset check {}` lists every problem of the dataset)", dir);
  throw std::invalid_argument(text);
}

}  // namespace uvd::policy
