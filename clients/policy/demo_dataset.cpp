#include "clients/policy/demo_dataset.h"

#include <filesystem>
#include <stdexcept>

#include "proto_lcm/image_codec.h"
#include "sim/episode.h"
#include "sim/episode_folder.h"

namespace uvd::policy {
namespace fs = std::filesystem;

std::string EmbeddedEpisode::order_text() const {
  std::string text;
  for (const std::string& s : order) text += (text.empty() ? "" : ",") + s;
  return text;
}

namespace {

// Embeds frames as the policy sees them at run time: through the wire codec (JPEG), as the sim
// sends them to uvdd and to the policy process, so training, relabeling and rollouts embed the
// same images.
Embeddings embed_as_on_the_wire(const std::vector<cv::Mat>& frames, encode::Encoder& encoder) {
  std::vector<cv::Mat> decoded;
  decoded.reserve(frames.size());
  for (const cv::Mat& frame : frames) decoded.push_back(proto::decode(proto::wire_image(frame)));
  return encoder.encode(decoded);
}

}  // namespace

EmbeddedEpisode load_episode(const std::string& folder, encode::Encoder& encoder) {
  return embed_episode(sim::read_episode(folder), folder, encoder);
}

EmbeddedEpisode embed_episode(const sim::Episode& episode, const std::string& name,
                              encode::Encoder& encoder) {
  if (episode.size() == 0) throw std::invalid_argument(name + ": empty episode");
  EmbeddedEpisode demo;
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

std::vector<EmbeddedEpisode> load_dataset(const std::string& dir, encode::Encoder& encoder,
                                          const LoadProgress& progress) {
  const std::vector<sim::DatasetEntry> index = sim::read_dataset_index(dir);
  std::vector<EmbeddedEpisode> demos;
  for (const sim::DatasetEntry& entry : index) {
    demos.push_back(load_episode((fs::path(dir) / entry.folder).string(), encoder));
    if (progress) progress(static_cast<int>(demos.size()), static_cast<int>(index.size()));
  }
  return demos;
}

}  // namespace uvd::policy
