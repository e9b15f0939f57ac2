/// @file Linear-time UVD decomposition that returns exactly what the O(L^2) definition returns.
///
/// Definition (per iteration, segment lo..cur): d_i = ||E_i - E_cur||, optionally divided by
/// d_lo; s_j = sum_i w(i-j) d_i / sum_i w(i-j) with w(r) = exp(-gamma r^2), both sums taken
/// over the whole segment in centre-out order (i = j, j-1, j+1, j-2, j+2, ...). Candidates are
/// strict interior local maxima; the latest e with cur - e > m and e > m becomes the subgoal.
///
/// Why the truncated sums are exact: every term is >= 0, so once the running sum S has absorbed
/// the terms within the radius, a later term t < ulp(S)/2 leaves S unchanged under
/// round-to-nearest. We stop adding terms as soon as a bound on every remaining term is below
/// 2^-55 S (< ulp(S)/2), so the truncated sum is the full sum bit for bit. The bound uses
/// d_i <= |E_i| + |E_cur| (triangle inequality), which needs no pass over the segment.
/// Only frames between cur and the accepted maximum (plus a kernel radius) are ever touched.

#include "daemon/core/decompose.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "daemon/core/distance.h"

namespace uvd {
namespace {

// A parameter value as people write it ("1e-06", "100", "nan"), for error messages.
template <typename T>
std::string number_text(T value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Throws std::invalid_argument naming `field` unless `value` is in `range`.
template <typename T>
void check_range(const char* field, ParamRange<T> range, T value, const char* when = "") {
  if (!range.contains(value)) {
    throw std::invalid_argument(std::string(field) + ": must be in [" + number_text(range.lo) +
                                ", " + number_text(range.hi) + "]" + when + ", got " +
                                number_text(value));
  }
}

constexpr double kNegligibleWeight = 1e-17;
// Strictly below half an ulp of any positive double x: ulp(x)/2 > 2^-54 x.
const double kAbsorbed = std::ldexp(1.0, -55);

// w(r) = exp(-gamma r^2), tabulated until it underflows to zero (or the longest segment).
class KernelTable {
 public:
  KernelTable(double gamma, int max_offset) {
    for (int r = 0; r <= max_offset; ++r) {
      const double w = std::exp(-gamma * static_cast<double>(r) * static_cast<double>(r));
      weights_.push_back(w);
      if (w == 0.0) break;
    }
  }
  // Weight at offset r (0 past the table).
  double operator()(int r) const {
    return r < static_cast<int>(weights_.size()) ? weights_[r] : 0.0;
  }

 private:
  std::vector<double> weights_;
};

template <typename Scalar>
using Matrix = EmbeddingMatrix<Scalar>;

// Names the first non-finite value of row i, or says the values are too large.
template <typename Scalar>
[[noreturn]] void reject_row(const Eigen::Ref<const Matrix<Scalar>>& embeddings, Eigen::Index i) {
  for (Eigen::Index k = 0; k < embeddings.cols(); ++k) {
    const double value = static_cast<double>(embeddings(i, k));
    if (!std::isfinite(value)) {
      throw std::invalid_argument("embeddings: frame " + std::to_string(i) +
                                  " has a non-finite value (" + std::to_string(value) +
                                  ") at dimension " + std::to_string(k));
    }
  }
  throw std::invalid_argument("embeddings: frame " + std::to_string(i) +
                              " has values too large for distances to be finite");
}

// One pass over the data: rejects non-finite frames and returns an upper bound on every row's
// norm (with a margin for the rounding of the lane sums).
template <typename Scalar>
double checked_max_norm(const Eigen::Ref<const Matrix<Scalar>>& embeddings) {
  const int dim = static_cast<int>(embeddings.cols());
  double best = 0.0;
  for (Eigen::Index i = 0; i < embeddings.rows(); ++i) {
    const double squared = squared_norm(embeddings.row(i).data(), dim);
    if (!std::isfinite(squared)) reject_row<Scalar>(embeddings, i);
    best = std::max(best, squared);
  }
  const double unit = std::numeric_limits<Scalar>::epsilon();
  return std::sqrt(best) * (1.0 + 2.0 * (dim + 16) * unit);
}

// The distance curve of one iteration, computed lazily from the goal backwards.
template <typename Scalar>
class SegmentCurve {
 public:
  // `buffer` holds at least cur + 1 doubles; this curve owns it while it lives.
  SegmentCurve(const Eigen::Ref<const Matrix<Scalar>>& embeddings, const KernelTable& kernel,
               int radius, double max_norm, int lo, int cur, bool normalize,
               std::vector<double>& buffer)
      : embeddings_(embeddings),
        kernel_(kernel),
        radius_(radius),
        lo_(lo),
        cur_(cur),
        computed_from_(cur + 1),
        distances_(buffer) {
    // d_i <= |E_i| + |E_cur| <= 2 max_norm, with room for the rounding of d itself.
    bound_ = 2.0 * max_norm * (1.0 + 1e-6);
    if (normalize) {
      const double first = raw_distance(lo);
      if (first > 0.0) {
        scale_ = first;
        bound_ /= first;
      }
    }
    // Away from the segment's ends the truncated denominator is the same for every frame.
    // It adds w(r) twice, not 2 w(r) once: the definition sums centre-out, one term per side
    // (j-r, then j+r), and (S + w) + w rounds twice where S + 2w rounds once, so only the two
    // separate additions give the reference sum bit for bit.
    interior_denominator_ = 1.0;
    for (int r = 1; r <= radius_; ++r) {
      interior_denominator_ += kernel_(r);
      interior_denominator_ += kernel_(r);
    }
  }

  // s_j, equal bit for bit to the full centre-out Nadaraya-Watson sums over the segment.
  double smoothed(int j) {
    const int left = j - lo_;
    const int right = cur_ - j;
    const int widest = std::max(left, right);
    const int reach = std::min(radius_, widest);
    compute_down_to(std::max(lo_, j - reach));
    const double* d = distances_.data();

    double numerator = d[j];
    double denominator = 1.0;
    if (left >= radius_ && right >= radius_) {
      for (int r = 1; r <= radius_; ++r) {
        const double w = kernel_(r);
        numerator += w * d[j - r];
        numerator += w * d[j + r];
      }
      denominator = interior_denominator_;
    } else {
      for (int r = 1; r <= reach; ++r) accumulate(j, r, numerator, denominator);
    }
    // Beyond the radius: add terms only while they could still change the sums.
    for (int r = reach + 1; r <= widest; ++r) {
      const double tail = kernel_(r) * bound_;
      if (tail == 0.0 || tail < kAbsorbed * numerator) break;
      accumulate(j, r, numerator, denominator);
    }
    return numerator / denominator;
  }

 private:
  // Adds the two terms at offset r (those inside the segment), left first.
  void accumulate(int j, int r, double& numerator, double& denominator) {
    const double w = kernel_(r);
    if (j - r >= lo_) {
      compute_down_to(j - r);
      numerator += w * distances_[j - r];
      denominator += w;
    }
    if (j + r <= cur_) {
      numerator += w * distances_[j + r];
      denominator += w;
    }
  }

  // Ensures d is known for frames i..cur (divided by d_lo when normalising).
  void compute_down_to(int i) {
    while (computed_from_ > i) {
      --computed_from_;
      distances_[computed_from_] = raw_distance(computed_from_) / scale_;
    }
  }

  double raw_distance(int i) const {
    return uvd::distance(embeddings_.row(i).data(), embeddings_.row(cur_).data(),
                         static_cast<int>(embeddings_.cols()));
  }

  const Eigen::Ref<const Matrix<Scalar>>& embeddings_;
  const KernelTable& kernel_;
  int radius_;
  int lo_;
  int cur_;
  int computed_from_;  // d is known for frames computed_from_..cur
  double scale_ = 1.0;
  double bound_ = 0.0;
  double interior_denominator_ = 1.0;
  std::vector<double>& distances_;  // by frame index
};

struct Segment {
  int lo;
  int cur;
};

int segment_start(const DecomposeParams& params, int cur) {
  return params.window ? std::max(0, cur - *params.window) : 0;
}

bool keep_going(const DecomposeParams& params, int cur) {
  const int limit = params.window ? *params.window : params.min_interval;
  return cur > limit && cur >= params.min_interval;
}

template <typename Scalar>
std::vector<int> decompose_impl(const Eigen::Ref<const Matrix<Scalar>>& embeddings,
                                const DecomposeParams& params) {
  validate(params);
  const int num_frames = static_cast<int>(embeddings.rows());
  if (num_frames == 0) throw std::invalid_argument("embeddings: no frames (L = 0)");
  if (embeddings.cols() == 0) throw std::invalid_argument("embeddings: zero dimensions (D = 0)");

  const KernelTable kernel(params.gamma, num_frames);
  const int radius = kernel_radius(params.gamma);
  const double max_norm = checked_max_norm<Scalar>(embeddings);
  const int m = params.min_interval;
  std::vector<double> buffer(num_frames);

  std::vector<int> reversed{num_frames - 1};
  int cur = num_frames - 1;
  while (keep_going(params, cur)) {
    const int lo = segment_start(params, cur);
    SegmentCurve<Scalar> curve(embeddings, kernel, radius, max_norm, lo, cur, params.normalize,
                               buffer);
    // Latest admissible candidate first: e <= cur - m - 1, e >= m + 1, lo < e < cur.
    const int first = std::min(cur - m - 1, cur - 1);
    const int last = std::max(m + 1, lo + 1);
    int found = -1;
    if (first >= last) {
      double right = curve.smoothed(first + 1);
      double middle = curve.smoothed(first);
      for (int e = first; e >= last; --e) {
        const double left = curve.smoothed(e - 1);
        if (middle > left && middle > right) {
          found = e;
          break;
        }
        right = middle;
        middle = left;
      }
    }
    if (found < 0) break;
    cur = found;
    reversed.push_back(cur);
  }
  return {reversed.rbegin(), reversed.rend()};
}

}  // namespace

void validate(const DecomposeParams& params) {
  check_range("min_interval", DecomposeParams::kMinIntervalRange, params.min_interval);
  check_range("gamma", DecomposeParams::kGammaRange, params.gamma);
  if (params.window)
    check_range("window", DecomposeParams::kWindowRange, *params.window, " when set");
}

int kernel_radius(double gamma) {
  // Smallest r with exp(-gamma (r+1)^2) < 1e-17, i.e. (r+1)^2 > ln(1e17) / gamma.
  const double threshold = -std::log(kNegligibleWeight) / gamma;
  int r = static_cast<int>(std::max(0.0, std::floor(std::sqrt(threshold)) - 1.0));
  while (std::exp(-gamma * double(r + 1) * double(r + 1)) >= kNegligibleWeight) ++r;
  while (r > 0 && std::exp(-gamma * double(r) * double(r)) < kNegligibleWeight) --r;
  return r;
}

std::vector<int> decompose(const EmbeddingsRef& embeddings, const DecomposeParams& params) {
  return decompose_impl<float>(embeddings, params);
}

std::vector<int> decompose(const EmbeddingsDRef& embeddings, const DecomposeParams& params) {
  return decompose_impl<double>(embeddings, params);
}

std::vector<DecompositionCurve> decomposition_curves(const EmbeddingsRef& embeddings,
                                                     const DecomposeParams& params,
                                                     const std::vector<int>& subgoals,
                                                     bool every_subgoal) {
  validate(params);
  std::vector<DecompositionCurve> curves;
  if (subgoals.empty() || embeddings.rows() == 0) return curves;
  const int num_frames = static_cast<int>(embeddings.rows());
  const KernelTable kernel(params.gamma, num_frames);
  const int radius = kernel_radius(params.gamma);
  const double max_norm = checked_max_norm<float>(embeddings);
  std::vector<double> buffer(num_frames);
  // Iterations run from the last subgoal back; the one after the earliest subgoal found nothing.
  for (int k = static_cast<int>(subgoals.size()) - 1; k >= 0; --k) {
    const int cur = subgoals[k];
    if (cur < 0 || cur >= num_frames) throw std::invalid_argument("subgoals: index out of range");
    if (k == 0 && !every_subgoal && !keep_going(params, cur)) break;
    DecompositionCurve curve;
    curve.goal = cur;
    curve.lo = segment_start(params, cur);
    SegmentCurve<float> segment(embeddings, kernel, radius, max_norm, curve.lo, cur,
                                params.normalize, buffer);
    for (int j = curve.lo; j <= cur; ++j) curve.smoothed.push_back(segment.smoothed(j));
    if (k > 0) curve.chosen = subgoals[k - 1];
    curves.push_back(std::move(curve));
  }
  return curves;
}

std::vector<int> budgets(const std::vector<int>& subgoals) {
  std::vector<int> result;
  int previous = -1;
  for (int g : subgoals) {
    result.push_back(g - previous);
    previous = g;
  }
  return result;
}

std::vector<int> relabel(const std::vector<int>& subgoals, int num_frames) {
  std::vector<int> labels(std::max(0, num_frames), 0);
  int k = 0;
  for (int t = 0; t < num_frames; ++t) {
    while (k < static_cast<int>(subgoals.size()) && subgoals[k] < t) ++k;
    labels[t] = std::min(k, static_cast<int>(subgoals.size()) - 1);
  }
  return labels;
}

}  // namespace uvd
