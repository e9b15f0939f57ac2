#pragma once
/// @file `uvd-policy dataset import`: a training dataset (clients/policy/dataset_folder.h) from
/// the outputs of `uvd batch run` (OUT/episodes/ID/embeddings.npy with its
/// embeddings.encoder.json and record.json) and the user's actions (ACTIONS/ID/actions.npy,
/// proprio.npy, optional meta.json and object_state.npy). Each episode of the dataset carries
/// the batch's embeddings instead of frames, so `train` uses them when its --encoder has their
/// fingerprint.

#include <cstdint>
#include <string>
#include <vector>

namespace uvd::policy {

/// Where import reads and writes.
struct ImportOptions {
  std::string batch;    ///< `uvd batch run --out` folder (with episodes/).
  std::string actions;  ///< Folder of ID/ folders with actions.npy and proprio.npy.
  std::string out;      ///< Dataset folder to write (must not exist, or be empty).
};

/// What import wrote.
struct ImportResult {
  int episodes = 0;                 ///< Episodes written (one per ACTIONS/ID folder).
  std::int64_t frames = 0;          ///< Steps, summed.
  std::vector<std::string> unused;  ///< Batch episodes without an ACTIONS/ID folder (left out).
  std::string encoder;              ///< The embeddings' encoder: "NAME (fingerprint F, D dims)".
};

/// Writes the dataset: per ACTIONS/ID folder, OUT/ID/ with the batch episode's embeddings.npy and
/// embeddings.encoder.json, the user's actions.npy, proprio.npy (and object_state.npy), and
/// meta.json (the user's, plus the batch's source and fps). The dataset is assembled aside,
/// checked like `uvd-policy dataset check` (row counts against the embeddings, dtypes, sizes
/// across episodes) and renamed into place only if it is clean. Throws std::invalid_argument
/// naming the option, or listing every problem (an ACTIONS/ID without a batch episode, a batch
/// episode that failed, a missing file, a check problem); nothing is left behind then.
ImportResult import_batch(const ImportOptions& options);

}  // namespace uvd::policy
