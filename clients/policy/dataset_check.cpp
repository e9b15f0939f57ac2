#include "clients/policy/dataset_check.h"

#include <fmt/format.h>

#include <optional>

namespace uvd::policy {

DatasetReport check_dataset(const std::string& dir, const CheckProgress& progress) {
  DatasetReport report;
  const std::vector<std::string> folders = list_episodes(dir, report.problems);
  report.episodes = static_cast<int>(folders.size());
  std::optional<DatasetEpisode> reference;           // sizes: the first with actions and proprio
  std::optional<DatasetEpisode> embedded_reference;  // encoder: the first with embeddings
  int done = 0;
  for (const std::string& folder : folders) {
    DatasetEpisode ep = read_dataset_episode(dir, folder, FrameReading::kCount, report.problems);
    report.frames += ep.size();
    ++report.frame_sources[ep.frames_source];
    if (ep.completion_steps) ++report.with_ground_truth;
    if (!ep.order.empty()) ++report.with_order;
    if (report.action_dim == 0) report.action_dim = static_cast<int>(ep.actions.cols());
    if (report.proprio_dim == 0) report.proprio_dim = static_cast<int>(ep.proprio.cols());
    if (reference) {
      compare_episodes(*reference, ep, report.problems);
    } else if (ep.actions.size() > 0 && ep.proprio.size() > 0) {
      reference = ep;
    }
    if (ep.embeddings) {
      const StoredEmbeddings& e = *ep.embeddings;
      ++report.embeddings[fmt::format("{} (fingerprint {}, {} dims)", e.encoder, e.fingerprint,
                                      e.values.cols())];
      if (!embedded_reference) {
        embedded_reference = ep;
      } else {
        const StoredEmbeddings& first = *embedded_reference->embeddings;
        if (e.fingerprint != first.fingerprint || e.values.cols() != first.values.cols()) {
          report.problems.push_back(
              {folder, dataset_files::kEmbeddingsMeta,
               fmt::format("encoder '{}' (fingerprint {}, {} dims), but {} has embeddings of "
                           "'{}' (fingerprint {}, {} dims): one dataset, one encoder",
                           e.encoder, e.fingerprint, e.values.cols(), embedded_reference->folder,
                           first.encoder, first.fingerprint, first.values.cols())});
        }
      }
    }
    if (progress) progress(++done, static_cast<int>(folders.size()));
  }
  return report;
}

std::string format_summary(const std::string& dir, const DatasetReport& r) {
  std::string sources;
  for (const auto& [source, count] : r.frame_sources) {
    sources += fmt::format("{}{} {}", sources.empty() ? "" : ", ", count,
                           source.empty() ? "without frames" : source);
  }
  std::string embeddings;
  for (const auto& [encoder, count] : r.embeddings)
    embeddings += fmt::format("; {} with embeddings.npy of {}", count, encoder);
  return fmt::format(
      "{}: {} episodes, {} frames, A = {} action entries, P = {} proprio entries; frames: {}{}; "
      "{} with a task order, {} with completion steps (ground truth); {} problem{}",
      dir, r.episodes, r.frames, r.action_dim, r.proprio_dim, sources.empty() ? "none" : sources,
      embeddings, r.with_order, r.with_ground_truth, r.problems.size(),
      r.problems.size() == 1 ? "" : "s");
}

}  // namespace uvd::policy
