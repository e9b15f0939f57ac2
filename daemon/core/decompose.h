#pragma once
/// @file UVD subgoal decomposition: exact semantics of the authors' implementation in O(L*D).

#include <optional>
#include <vector>

#include "daemon/core/embeddings.h"

namespace uvd {

/// The inclusive range of valid values of a parameter.
template <typename T>
struct ParamRange {
  T lo;  ///< Smallest valid value.
  T hi;  ///< Largest valid value.
  /// True if lo <= value <= hi (false for NaN).
  constexpr bool contains(T value) const { return lo <= value && value <= hi; }
};

/// Parameters of the decomposition (paper section 3.1, Appendix A.1). The member initialisers
/// are the defaults and the k*Range constants the bounds of every program that sets them;
/// validate() enforces the bounds.
struct DecomposeParams {
  /// m: 0 lets subgoals be adjacent; the upper end keeps index arithmetic (m + 1) in range.
  static constexpr ParamRange<int> kMinIntervalRange{0, 1'000'000};
  /// gamma: below 1e-6 the kernel radius (sqrt(39 / gamma) frames) gets absurd; above about 39
  /// it is already 0 (no smoothing), so values up to 100 cover everything that differs.
  static constexpr ParamRange<double> kGammaRange{1e-6, 100.0};
  /// W when set (an option table spells "not set" as 0).
  static constexpr ParamRange<int> kWindowRange{1, 1'000'000};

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

/// The full smoothed curve of every iteration that produced `subgoals` (O(L*radius) each),
/// latest goal first. `every_subgoal`: also the curve to the earliest subgoal, whose iteration
/// ends the decomposition without computing it (per-frame statistics need it).
std::vector<DecompositionCurve> decomposition_curves(const EmbeddingsRef& embeddings,
                                                     const DecomposeParams& params,
                                                     const std::vector<int>& subgoals,
                                                     bool every_subgoal = false);

/// Subgoal budgets B_k = g_k - g_{k-1}, with g_{-1} = -1.
std::vector<int> budgets(const std::vector<int>& subgoals);

/// Goal relabeling: frame t gets the index k of the first subgoal g_k >= t.
std::vector<int> relabel(const std::vector<int>& subgoals, int num_frames);

}  // namespace uvd
