#include "clients/policy/training_set.h"

#include <stdexcept>

namespace uvd::policy {

TrainingSet make_training_set(const std::vector<Demo>& demos, const LabelMethod& method,
                              const DecomposeParams& params, std::uint64_t seed) {
  if (demos.empty()) throw std::invalid_argument("training set: no demonstrations");
  const Demo& first = demos.front();
  int rows = 0;
  for (const Demo& d : demos) {
    if (d.embeddings.cols() != first.embeddings.cols() ||
        d.actions.cols() != first.actions.cols() || d.proprio.cols() != first.proprio.cols()) {
      throw std::invalid_argument(d.folder + ": embedding, action or proprio size differs from " +
                                  first.folder);
    }
    rows += d.size();
  }
  TrainingSet set;
  set.embeddings.resize(rows, first.embeddings.cols());
  set.actions.resize(rows, first.actions.cols());
  set.proprio.resize(rows, first.proprio.cols());
  set.goal.reserve(rows);
  int offset = 0;
  for (const Demo& d : demos) {
    set.embeddings.middleRows(offset, d.size()) = d.embeddings;
    set.actions.middleRows(offset, d.size()) = d.actions;
    set.proprio.middleRows(offset, d.size()) = d.proprio;
    for (int g : goal_frames(d, method, params, seed)) set.goal.push_back(offset + g);
    offset += d.size();
  }
  return set;
}

}  // namespace uvd::policy
