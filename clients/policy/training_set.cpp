#include "clients/policy/training_set.h"

#include <stdexcept>

namespace uvd::policy {

TrainingSet make_training_set(const std::vector<EmbeddedEpisode>& demos, const LabelMethod& method,
                              const DecomposeParams& params, std::uint64_t seed) {
  if (demos.empty()) throw std::invalid_argument("training set: no demonstrations");
  const EmbeddedEpisode& first = demos.front();
  int rows = 0;
  for (const EmbeddedEpisode& d : demos) {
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
  for (const EmbeddedEpisode& d : demos) {
    set.embeddings.middleRows(offset, d.size()) = d.embeddings;
    set.actions.middleRows(offset, d.size()) = d.actions;
    set.proprio.middleRows(offset, d.size()) = d.proprio;
    for (int g : goal_frames(d, method, params, seed)) set.goal.push_back(offset + g);
    offset += d.size();
  }
  return set;
}

int drop_idle_samples(TrainingSet& set, const std::vector<EmbeddedEpisode>& demos,
                      double min_displacement) {
  if (min_displacement <= 0) return 0;
  if (set.actions.cols() < 4)
    throw std::invalid_argument("training set: idle steps need [dx, dy, dz, gripper] actions");
  std::vector<int> kept;
  kept.reserve(set.size());
  int offset = 0;
  for (const EmbeddedEpisode& d : demos) {
    for (int t = 0; t < d.size(); ++t) {
      const int row = offset + t;
      const bool still = set.actions.row(row).head<3>().norm() < min_displacement;
      const bool gripper_same = t > 0 && (set.actions(row, 3) > 0) == (set.actions(row - 1, 3) > 0);
      if (!(still && gripper_same)) kept.push_back(row);
    }
    offset += d.size();
  }
  if (offset != set.size())
    throw std::invalid_argument("training set: the demos do not match the set's rows");
  const int dropped = set.size() - static_cast<int>(kept.size());
  set.samples = std::move(kept);
  return dropped;
}

int lead_grasp_labels(TrainingSet& set, const std::vector<EmbeddedEpisode>& demos, int lead) {
  if (lead <= 0) return 0;
  if (set.actions.cols() < 4)
    throw std::invalid_argument("training set: grasp labels need [dx, dy, dz, gripper] actions");
  const Eigen::VectorXf gripper = set.actions.col(3);
  int relabelled = 0;
  int offset = 0;
  for (const EmbeddedEpisode& d : demos) {
    for (int t = 1; t < d.size(); ++t) {
      const int row = offset + t;
      if (!(gripper[row] > 0 && gripper[row - 1] <= 0)) continue;
      for (int k = 1; k <= lead && t - k >= 0 && gripper[row - k] <= 0; ++k) {
        set.actions(row - k, 3) = gripper[row];
        ++relabelled;
      }
    }
    offset += d.size();
  }
  if (offset != set.size())
    throw std::invalid_argument("training set: the demos do not match the set's rows");
  return relabelled;
}

int weight_grasp_frames(TrainingSet& set, const std::vector<EmbeddedEpisode>& demos, int weight) {
  if (set.actions.cols() < 4)
    throw std::invalid_argument("training set: grasp frames need [dx, dy, dz, gripper] actions");
  std::vector<bool> grasp(set.size(), false);
  int offset = 0;
  for (const EmbeddedEpisode& d : demos) {
    for (int t = 1; t < d.size(); ++t) {
      const int row = offset + t;
      grasp[row] = set.actions(row, 3) > 0 && set.actions(row - 1, 3) <= 0;
    }
    offset += d.size();
  }
  if (offset != set.size())
    throw std::invalid_argument("training set: the demos do not match the set's rows");
  if (set.samples.empty()) {
    set.samples.resize(set.size());
    for (int row = 0; row < set.size(); ++row) set.samples[row] = row;
  }
  std::vector<int> extra;
  int found = 0;
  for (const int row : set.samples) {
    if (!grasp[row]) continue;
    ++found;
    if (weight > 1) extra.insert(extra.end(), weight - 1, row);
  }
  set.samples.insert(set.samples.end(), extra.begin(), extra.end());
  return found;
}

}  // namespace uvd::policy
