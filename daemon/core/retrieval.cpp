/// @file Exact brute-force nearest-neighbour retrieval of subgoal labels.

#include "daemon/core/retrieval.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "daemon/core/distance.h"

namespace uvd {

NearestGoalIndex::NearestGoalIndex(Embeddings frames, std::vector<int> labels)
    : frames_(std::move(frames)), labels_(std::move(labels)) {
  if (labels_.size() != static_cast<std::size_t>(frames_.rows())) {
    throw std::invalid_argument("labels: expected " + std::to_string(frames_.rows()) +
                                " entries (one per frame), got " + std::to_string(labels_.size()));
  }
  if (frames_.rows() == 0) throw std::invalid_argument("frames: at least one is needed");
}

NearestFrame NearestGoalIndex::query_one(const Eigen::Ref<const Embedding>& query) const {
  if (query.size() != frames_.cols()) {
    throw std::invalid_argument("query: dimension " + std::to_string(query.size()) +
                                " does not match the index's " + std::to_string(frames_.cols()));
  }
  const int dim = static_cast<int>(frames_.cols());
  double best = std::numeric_limits<double>::infinity();
  int best_row = 0;
  for (int row = 0; row < frames_.rows(); ++row) {
    const double d2 = squared_distance(query.data(), frames_.row(row).data(), dim);
    if (d2 < best) {
      best = d2;
      best_row = row;
    }
  }
  return {best_row, labels_[best_row], std::sqrt(best)};
}

std::vector<NearestFrame> NearestGoalIndex::query(const EmbeddingsRef& queries) const {
  std::vector<NearestFrame> answers;
  answers.reserve(queries.rows());
  for (Eigen::Index q = 0; q < queries.rows(); ++q) {
    answers.push_back(query_one(queries.row(q).transpose()));
  }
  return answers;
}

}  // namespace uvd
