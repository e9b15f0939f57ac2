#pragma once
/// @file UVD subgoal decomposition: exact semantics of the authors' implementation in O(L*D).

#include <optional>
#include <vector>

#include "daemon/core/embeddings.h"

namespace uvd {

/// Parameters of the decomposition (paper section 3.1, Appendix A.1).
struct DecomposeParams {
  /// Minimal number of frames between two subgoals (m).
  int min_interval = 18;
  /// RBF bandwidth of the Nadaraya-Watson smoother, in 1/frame^2.
  double gamma = 0.08;
  /// If set, each iteration only looks back this many frames (W).
  std::optional<int> window;
  /// Divide each distance curve by its value at the segment start.
  bool normalize = false;
};

/// Throws std::invalid_argument naming the offending field if `params` is out of bounds.
void validate(const DecomposeParams& params);

/// Subgoal frame indices, chronological; the last frame is always the last subgoal.
/// Throws std::invalid_argument for L = 0 or a non-finite value (naming the frame).
std::vector<int> decompose(const EmbeddingsRef& embeddings, const DecomposeParams& params);
/// Same as above for double-precision embeddings.
std::vector<int> decompose(const EmbeddingsDRef& embeddings, const DecomposeParams& params);

/// Kernel radius beyond which a weight is below 1e-17 of the centre weight: the smallest r
/// with exp(-gamma * (r+1)^2) < 1e-17.
int kernel_radius(double gamma);

/// One iteration's smoothed distance curve, for plots (Fig. 3 of the paper).
struct DecompositionCurve {
  int lo = 0;                    ///< First frame of the segment.
  int goal = 0;                  ///< The subgoal the distances are measured to.
  std::vector<double> smoothed;  ///< Smoothed distance for frames lo..goal.
  std::optional<int> chosen;     ///< The maximum accepted as the next subgoal, if any.
};

/// The full smoothed curve of every iteration that produced `subgoals` (O(L*radius) each).
std::vector<DecompositionCurve> decomposition_curves(const EmbeddingsRef& embeddings,
                                                     const DecomposeParams& params,
                                                     const std::vector<int>& subgoals);

/// Subgoal budgets B_k = g_k - g_{k-1}, with g_{-1} = -1.
std::vector<int> budgets(const std::vector<int>& subgoals);

/// Goal relabeling: frame t gets the index k of the first subgoal g_k >= t.
std::vector<int> relabel(const std::vector<int>& subgoals, int num_frames);

}  // namespace uvd
