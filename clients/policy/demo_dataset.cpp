#include "clients/policy/demo_dataset.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <variant>

#include "clients/policy/policy_step.h"
#include "daemon/encode/frame_source.h"
#include "daemon/io/npy.h"
#include "proto_lcm/image_codec.h"

namespace uvd::policy {
namespace fs = std::filesystem;

std::string Demo::order_text() const {
  std::string text;
  for (const std::string& s : order) text += (text.empty() ? "" : ",") + s;
  return text;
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

FrameMatrix read_matrix(const fs::path& path, int rows) {
  io::NpyEmbeddings m;
  try {
    m = io::read_embeddings_npy(path.string());
  } catch (const io::NpyError& e) {
    throw std::invalid_argument(e.what());
  }
  if (!std::holds_alternative<Embeddings>(m)) {
    throw std::invalid_argument(path.string() + ": expected float32");
  }
  FrameMatrix out = std::get<Embeddings>(m);
  if (out.rows() != rows) {
    throw std::invalid_argument(path.string() + ": " + std::to_string(out.rows()) +
                                " rows, but meta.json num_steps is " + std::to_string(rows));
  }
  return out;
}

std::vector<cv::Mat> read_frames(const fs::path& folder) {
  std::unique_ptr<encode::FrameSource> source;
  if (fs::is_directory(folder / "frames")) {
    source = encode::open_frames_dir((folder / "frames").string());
  } else if (fs::exists(folder / "video.mp4")) {
    source = encode::open_video((folder / "video.mp4").string());
  } else {
    throw std::invalid_argument(folder.string() + ": neither frames/ nor video.mp4");
  }
  std::vector<cv::Mat> frames;
  while (auto frame = source->next()) frames.push_back(frame->rgb);
  return frames;
}

// Embeds frames as the policy sees them at run time: through the wire codec (JPEG), as the sim
// sends them to uvdd and to the policy process, so training, relabeling and rollouts embed the
// same images.
Embeddings embed_as_on_the_wire(const std::vector<cv::Mat>& frames, encode::Encoder& encoder) {
  std::vector<cv::Mat> decoded;
  decoded.reserve(frames.size());
  for (const cv::Mat& frame : frames) decoded.push_back(proto::decode(wire_image(frame)));
  return encoder.encode(decoded);
}

}  // namespace

Demo load_demo(const std::string& folder, encode::Encoder& encoder) {
  const fs::path root(folder);
  const nlohmann::json meta = read_json(root / "meta.json");
  Demo demo;
  demo.folder = folder;
  try {
    demo.order = meta.at("task_order").get<std::vector<std::string>>();
    demo.seed = meta.at("seed").get<std::uint64_t>();
    for (const auto& c : meta.at("completion_steps")) {
      if (!c.is_null()) demo.completions.push_back(c.get<int>());
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument((root / "meta.json").string() + ": " + e.what());
  }
  const int steps = meta.value("num_steps", 0);
  if (steps <= 0) {
    throw std::invalid_argument((root / "meta.json").string() + ": num_steps must be > 0");
  }
  const std::vector<cv::Mat> frames = read_frames(root);
  if (static_cast<int>(frames.size()) != steps) {
    throw std::invalid_argument(folder + ": " + std::to_string(frames.size()) +
                                " frames, but meta.json num_steps is " + std::to_string(steps));
  }
  demo.actions = read_matrix(root / "actions.npy", steps);
  demo.proprio = read_matrix(root / "proprio.npy", steps);
  demo.width = frames.front().cols;
  demo.height = frames.front().rows;
  demo.embeddings = embed_as_on_the_wire(frames, encoder);
  return demo;
}

Demo embed_episode(const sim::Episode& episode, const std::string& name, encode::Encoder& encoder) {
  if (episode.size() == 0) throw std::invalid_argument(name + ": empty episode");
  Demo demo;
  demo.folder = name;
  for (sim::Subtask s : episode.order) demo.order.push_back(sim::subtask_name(s));
  demo.seed = episode.seed;
  demo.completions = episode.completion_frames();
  demo.actions = episode.actions;
  demo.proprio = episode.proprio;
  demo.width = episode.frames.front().cols;
  demo.height = episode.frames.front().rows;
  demo.embeddings = embed_as_on_the_wire(episode.frames, encoder);
  return demo;
}

std::vector<Demo> load_dataset(const std::string& dir, encode::Encoder& encoder,
                               const LoadProgress& progress) {
  const fs::path index_path = fs::path(dir) / "index.json";
  const nlohmann::json index = read_json(index_path);
  if (!index.is_array() || index.empty()) {
    throw std::invalid_argument(index_path.string() + ": expected a non-empty list of episodes");
  }
  std::vector<Demo> demos;
  for (const auto& entry : index) {
    if (!entry.contains("folder") || !entry["folder"].is_string()) {
      throw std::invalid_argument(index_path.string() + ": an entry has no \"folder\"");
    }
    demos.push_back(
        load_demo((fs::path(dir) / entry["folder"].get<std::string>()).string(), encoder));
    if (progress) progress(static_cast<int>(demos.size()), static_cast<int>(index.size()));
  }
  return demos;
}

}  // namespace uvd::policy
