/// @file The per-frame statistics CSV.

#include "clients/cli/decompose_stats.h"

#include <fmt/format.h>

#include <map>

#include "clients/cli/timecode.h"
#include "daemon/core/distance.h"

namespace uvd::cli {

void write_stats_csv(std::ostream& out, const EmbeddingsRef& embeddings,
                     const DecomposeParams& params, const std::vector<int>& subgoals,
                     const std::vector<int>& source_frames,
                     const std::vector<std::optional<double>>& times) {
  const int num_frames = static_cast<int>(embeddings.rows());
  const int dim = static_cast<int>(embeddings.cols());
  std::map<int, DecompositionCurve> curves;  // by goal
  for (auto& c : decomposition_curves(embeddings, params, subgoals, true)) curves[c.goal] = c;
  const std::vector<int> labels = relabel(subgoals, num_frames);
  out << "frame,source_frame,time_s,timecode,segment,subgoal,distance,smoothed_distance,"
         "is_subgoal\n";
  for (int t = 0; t < num_frames; ++t) {
    const int k = labels[t];
    const int goal = subgoals[k];
    const DecompositionCurve& curve = curves.at(goal);
    const float* g = embeddings.row(goal).data();
    double scale = 1.0;
    if (params.normalize) {
      const double first = distance(embeddings.row(curve.lo).data(), g, dim);
      if (first > 0) scale = first;
    }
    const double d = distance(embeddings.row(t).data(), g, dim) / scale;
    std::string smoothed;
    if (t >= curve.lo && t - curve.lo < static_cast<int>(curve.smoothed.size()))
      smoothed = fmt::format("{:.9g}", curve.smoothed[t - curve.lo]);
    std::string seconds;
    std::string code;
    if (static_cast<std::size_t>(t) < times.size() && times[t].has_value()) {
      const double time = times[t].value_or(0.0);
      seconds = fmt::format("{:.6f}", time);
      if (time >= 0) code = timecode(time);
    }
    out << t << ',' << source_frames.at(t) << ',' << seconds << ',' << code << ',' << k << ','
        << goal << ',' << fmt::format("{:.9g}", d) << ',' << smoothed << ',' << (goal == t ? 1 : 0)
        << '\n';
  }
}

}  // namespace uvd::cli
