#pragma once
/// @file `uvd-policy dataset check`: every problem of a dataset folder (clients/policy/
/// dataset_folder.h), found by reading all of it the way `train` does, and a summary.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "clients/policy/dataset_folder.h"

namespace uvd::policy {

/// What check_dataset found.
struct DatasetReport {
  std::vector<DatasetProblem> problems;      ///< Every problem, in episode order.
  int episodes = 0;                          ///< Episode folders.
  std::int64_t frames = 0;                   ///< Steps (rows of actions.npy), summed.
  int action_dim = 0;                        ///< A of the first episode that has actions (0: none).
  int proprio_dim = 0;                       ///< P of the first episode that has proprio.
  std::map<std::string, int> frame_sources;  ///< "frames/", "video.mp4", "": episodes each.
  /// Episodes with embeddings.npy, by "ENCODER (fingerprint F, D dims)".
  std::map<std::string, int> embeddings;
  int with_ground_truth = 0;  ///< Episodes with completion_steps (the sim's).
  int with_order = 0;         ///< Episodes with a task order (or task name).

  bool clean() const { return problems.empty(); }
};

/// Called after each episode with (checked, total).
using CheckProgress = std::function<void(int done, int total)>;

/// Reads every episode of `dir` (decoding every frame) and names every problem: those of
/// list_episodes and read_dataset_episode, action or proprio sizes that differ between
/// episodes (compare_episodes), and stored embeddings of different encoders or sizes. Throws
/// std::invalid_argument only if `dir` is not a folder.
DatasetReport check_dataset(const std::string& dir, const CheckProgress& progress = {});

/// The summary line: "DIR: N episodes, F frames, A actions, P proprio; ...; K problems".
std::string format_summary(const std::string& dir, const DatasetReport& report);

}  // namespace uvd::policy
