#pragma once
/// @file The subgoal list (uvd.subgoals_t) of a task record: one builder for the lists of a demo
/// being recorded, of a finished demo and of a stored task asked for with GET_TASK.

#include <string>

#include "daemon/uvdd/task_store.h"
#include "uvd/subgoals_t.hpp"
#include "uvd/task_t.hpp"

namespace uvd::uvdd {

/// What `task` determines of its subgoal list: encoder, num_frames, dim, the decomposition
/// parameters, the subgoal rows with their frame indices, budgets, embeddings and thumbnails,
/// and the missing frames. The caller sets utime, stream, is_final, stored, num_dropped and
/// decompose_ms (left 0 / empty / false). `task` must be valid (validate_task).
uvd::subgoals_t subgoal_list(const uvd::task_t& task);

/// The answer to GET_TASK: the final list of stored task `task` (its subgoal embeddings from
/// its matrix: its record keeps no embedding rows), echoing `stream` (is_final and stored true,
/// num_dropped -1 since a task does not keep it, decompose_ms 0).
uvd::subgoals_t stored_task_subgoals(const StoredTask& task, const std::string& stream);

}  // namespace uvd::uvdd
