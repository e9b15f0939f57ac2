/// @file The subgoal list (uvd.subgoals_t) of a task record.

#include "daemon/uvdd/subgoal_list.h"

#include "daemon/bus/bus.h"

namespace uvd::uvdd {

namespace {

// subgoal_list() without the embeddings.
uvd::subgoals_t subgoal_list_without_embeddings(const uvd::task_t& task) {
  uvd::subgoals_t out{};
  out.episode = task.id;
  out.encoder = task.encoder;
  out.num_frames = task.num_frames;
  out.dim = task.dim;
  out.min_interval = task.min_interval;
  out.gamma = task.gamma;
  out.window = task.window;
  out.normalize = task.normalize;
  out.num_subgoals = task.num_subgoals;
  out.subgoals = task.subgoals;
  out.budgets = task.budgets;
  for (const int row : task.subgoals) out.subgoal_frames.push_back(task.frame_indices[row]);
  out.thumbnails = task.thumbnails;
  out.num_missing = task.num_missing;
  out.missing_frames = task.missing_frames;
  return out;
}

}  // namespace

uvd::subgoals_t subgoal_list(const uvd::task_t& task) {
  uvd::subgoals_t out = subgoal_list_without_embeddings(task);
  for (const int row : task.subgoals) out.embeddings.push_back(task.embeddings[row]);
  return out;
}

uvd::subgoals_t stored_task_subgoals(const StoredTask& task, const std::string& stream) {
  uvd::subgoals_t out = subgoal_list_without_embeddings(task.record);
  for (int k = 0; k < task.subgoals.rows(); ++k)
    out.embeddings.emplace_back(task.subgoals.row(k).data(),
                                task.subgoals.row(k).data() + task.subgoals.cols());
  out.utime = bus::now_utime();
  out.stream = stream;
  out.is_final = true;
  out.stored = true;
  out.num_dropped = -1;
  out.decompose_ms = 0;
  return out;
}

}  // namespace uvd::uvdd
