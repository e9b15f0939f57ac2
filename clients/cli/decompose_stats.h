#pragma once
/// @file `uvd decompose --stats-csv`: one row per decomposed frame, to plot and tune without
/// reading report.json (PySceneDetect's --stats file).

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "daemon/core/decompose.h"

namespace uvd::cli {

/// Writes the header and one row per frame t of `embeddings`:
/// frame (row), source_frame (`source_frames[t]`), time_s and timecode (empty if unknown),
/// segment (the index k of t's subgoal), subgoal (its row g_k), distance (raw ||E_t - E_gk||,
/// divided by the segment start's as the decomposition does under --normalize),
/// smoothed_distance (the decomposition's smoothed curve to g_k; empty where its look-back
/// --window does not reach), is_subgoal (1 if t is a subgoal, else 0).
void write_stats_csv(std::ostream& out, const EmbeddingsRef& embeddings,
                     const DecomposeParams& params, const std::vector<int>& subgoals,
                     const std::vector<int>& source_frames,
                     const std::vector<std::optional<double>>& times);

}  // namespace uvd::cli
