#include "clients/policy/demo_dataset.h"

#include <fmt/format.h>

#include <stdexcept>

#include "clients/policy/dataset_folder.h"
#include "proto_lcm/image_codec.h"
#include "sim/episode.h"

namespace uvd::policy {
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
  return encoder.encode(proto::as_on_the_wire(frames));
}

}  // namespace

EmbeddedEpisode embed_episode(const sim::Episode& episode, const std::string& name,
                              encode::Encoder& encoder, encode::Encoder* subgoal_encoder) {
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
  if (subgoal_encoder) {
    demo.subgoal_embeddings = embed_as_on_the_wire(episode.frames, *subgoal_encoder);
  }
  return demo;
}

std::vector<EmbeddedEpisode> load_dataset(const std::string& dir, encode::Encoder& encoder,
                                          const LoadProgress& progress) {
  std::vector<DatasetProblem> problems;
  const std::vector<std::string> folders = list_episodes(dir, problems);
  throw_if_problems("--data", dir, problems);
  std::vector<EmbeddedEpisode> demos;
  std::optional<DatasetEpisode> reference;  // the first episode, without its frames
  for (const std::string& folder : folders) {
    // After a problem, the rest are still read (to name every problem), not embedded.
    DatasetEpisode ep =
        read_dataset_episode(dir, folder, FrameReading::kKeep, problems, encoder.fingerprint());
    if (reference) {
      compare_episodes(*reference, ep, problems);
    } else if (ep.actions.size() > 0 && ep.proprio.size() > 0) {
      reference = ep;
      reference->frames.clear();
    }
    EmbeddedEpisode demo;
    demo.folder = ep.path;
    demo.order = ep.order;
    demo.seed = ep.seed;
    demo.has_ground_truth = ep.completion_steps.has_value();
    if (ep.completion_steps) {
      for (const auto& c : *ep.completion_steps) {
        if (c) demo.completions.push_back(*c);
      }
    }
    demo.width = ep.width;
    demo.height = ep.height;
    if (ep.embeddings && ep.embeddings->fingerprint == encoder.fingerprint()) {
      if (ep.embeddings->values.cols() != encoder.dim()) {
        problems.push_back(
            {folder, dataset_files::kEmbeddings,
             fmt::format("{} columns, but encoder '{}' makes {}", ep.embeddings->values.cols(),
                         encoder.name(), encoder.dim())});
      }
      demo.embeddings = std::move(ep.embeddings->values);
      demo.embedded_from = dataset_files::kEmbeddings;
    } else if (ep.embeddings && ep.frames_source.empty()) {
      problems.push_back(
          {folder, dataset_files::kEmbeddingsMeta,
           fmt::format("embeddings.npy is of encoder '{}' (fingerprint {}), but --encoder '{}' "
                       "has fingerprint {}: train with that encoder, or add the frames (frames/ "
                       "or video.mp4) to embed them with this one",
                       ep.embeddings->encoder, ep.embeddings->fingerprint, encoder.name(),
                       encoder.fingerprint())});
    }
    if (!problems.empty()) continue;
    if (demo.embedded_from.empty()) {
      demo.embeddings = embed_as_on_the_wire(ep.frames, encoder);
      demo.embedded_from = ep.frames_source;
    }
    demo.actions = std::move(ep.actions);
    demo.proprio = std::move(ep.proprio);
    demos.push_back(std::move(demo));
    if (progress) progress(static_cast<int>(demos.size()), static_cast<int>(folders.size()));
  }
  throw_if_problems("--data", dir, problems);
  return demos;
}

void attach_subgoal_embeddings(std::vector<EmbeddedEpisode>& demos, const std::string& dir,
                               encode::Encoder& encoder, const LoadProgress& progress) {
  std::vector<EmbeddedEpisode> again = load_dataset(dir, encoder, progress);
  // Demos may have been dropped since (failed ones): match by folder.
  std::size_t next = 0;
  for (EmbeddedEpisode& demo : demos) {
    while (next < again.size() && again[next].folder != demo.folder) ++next;
    if (next == again.size() || again[next].size() != demo.size()) {
      throw std::invalid_argument("--subgoal-encoder: " + demo.folder + " is not an episode of " +
                                  dir + " with the same frames");
    }
    demo.subgoal_embeddings = std::move(again[next].embeddings);
    ++next;
  }
}

}  // namespace uvd::policy
