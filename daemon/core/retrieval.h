#pragma once
/// @file Exact nearest-neighbour goal retrieval (paper section 3.3).

#include <vector>

#include "daemon/core/embeddings.h"

namespace uvd {

/// The answer for one query.
struct NearestFrame {
  int frame = -1;       ///< Row of the nearest training frame.
  int subgoal = -1;     ///< The subgoal label of that frame.
  double distance = 0;  ///< L2 distance to it.
};

/// Training frames with their assigned subgoals; answers nearest (L2) queries exactly.
class NearestGoalIndex {
 public:
  /// `frames` is N x D, `labels` has N entries. Throws std::invalid_argument on mismatch.
  NearestGoalIndex(Embeddings frames, std::vector<int> labels);

  /// The nearest training frame to each row of `queries` (Q x D); ties go to the lower row.
  std::vector<NearestFrame> query(const EmbeddingsRef& queries) const;
  /// The nearest training frame to one embedding.
  NearestFrame query_one(const Eigen::Ref<const Embedding>& query) const;

  /// Number of training frames.
  int size() const { return static_cast<int>(frames_.rows()); }

 private:
  Embeddings frames_;
  std::vector<int> labels_;
};

}  // namespace uvd
