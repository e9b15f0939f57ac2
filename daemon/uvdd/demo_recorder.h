#pragma once
/// @file One demonstration being recorded: embeddings in frame order, what went missing, and
/// its decomposition (provisional or final).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "daemon/core/decompose.h"
#include "daemon/uvdd/index_ranges.h"
#include "uvd/image_data_t.hpp"
#include "uvd/subgoals_t.hpp"
#include "uvd/task_t.hpp"

namespace uvd::uvdd {

/// A run of frame indices that never arrived.
struct FrameGap {
  int first = 0;  ///< First missing index.
  int last = 0;   ///< Last missing index.
};

/// Accumulates one demo episode of one stream. Not thread-safe (one worker at a time).
class DemoRecorder {
 public:
  /// Records `episode`; frame indices run from 0 to `max_frames` - 1. Throws
  /// std::invalid_argument naming the field if `params` is out of bounds.
  DemoRecorder(std::string episode, DecomposeParams params, int max_frames);

  /// Adds the `dim`-d embedding of frame `frame_index`, made by the encoder of fingerprint
  /// `encoder` (uvdd's own, or the sender's for frame_embedding_t), with its thumbnail (empty
  /// without an image). The first frame sets the demo's encoder and dim. Returns the frames
  /// skipped since the previous one that were not already known missing (a gap). Throws
  /// proto::ProtocolError: kDemoTooLong if `frame_index` is not below max_frames,
  /// kDemoOutOfOrder if it is not after the previous frame or was reported missing,
  /// kEncoderMismatch if `encoder` or `dim` differ from the demo's earlier frames'.
  std::optional<FrameGap> add(int frame_index, const std::string& encoder, const float* embedding,
                              int dim, uvd::image_data_t thumbnail);
  /// Marks a frame that will never be added: dropped on a full queue or rejected (indices
  /// outside [0, max_frames) are ignored: they were refused, not lost).
  void mark_missing(int frame_index, bool dropped);
  /// Frames expected up to `num_frames` (the sender's count, capped at max_frames) that never
  /// arrived at the end.
  std::optional<FrameGap> close(int num_frames);
  /// Share of the expected frames (recorded + missing) that are missing, 0 if none expected.
  double missing_fraction() const;

  /// Decomposes what was recorded; `final` marks the list of a finished demo.
  /// Throws proto::ProtocolError: kEmptyDemo if there are no frames, kBadEmbedding if the
  /// decomposition rejects them (a NaN or Inf value).
  uvd::subgoals_t subgoals(bool final) const;
  /// The task record of the finished demo, from its final subgoal list.
  uvd::task_t task(const uvd::subgoals_t& final_subgoals, std::int64_t created_utime) const;

  /// The episode id.
  const std::string& episode() const { return episode_; }
  /// Frames recorded.
  int num_frames() const { return static_cast<int>(frame_indices_.size()); }
  /// Bytes of what it recorded: embeddings, frame indices and thumbnails (not the vectors'
  /// spare capacity, mostly untouched pages; MemoryBudget's copies cover a reallocation).
  std::int64_t memory_bytes() const;

 private:
  // The record of what was recorded with subgoal rows `rows` (what the lists are built from).
  uvd::task_t record(const std::vector<int>& rows, std::int64_t created_utime) const;

  std::string episode_;
  std::string encoder_;  // set by the first frame
  int dim_ = 0;
  DecomposeParams params_;
  int max_frames_;
  std::vector<float> embeddings_;  // row-major, num_frames x dim
  std::vector<int> frame_indices_;
  std::vector<uvd::image_data_t> thumbnails_;
  std::int64_t thumbnail_bytes_ = 0;  // their data
  IndexRanges missing_;
  int dropped_ = 0;
  int next_index_ = 0;  // every index below is recorded or missing
};

}  // namespace uvd::uvdd
