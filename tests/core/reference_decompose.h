#pragma once
/// @file The straightforward O(L^2) UVD decomposition: a full kernel matrix per iteration, as the
/// authors' Python does. Kept here as the reference the linear-time version must equal exactly.

#include <algorithm>
#include <cmath>
#include <vector>

#include "daemon/core/decompose.h"
#include "daemon/core/distance.h"

namespace uvd::testing {

/// The smoothed distance curve of frames lo..cur to frame cur, from the full kernel matrix.
template <typename Matrix>
std::vector<double> reference_curve(const Matrix& embeddings, int lo, int cur,
                                    const DecomposeParams& params) {
  const int dim = static_cast<int>(embeddings.cols());
  const int n = cur - lo + 1;
  std::vector<double> d(n);
  for (int i = 0; i < n; ++i) {
    d[i] = distance(embeddings.row(lo + i).data(), embeddings.row(cur).data(), dim);
  }
  if (params.normalize && d[0] > 0.0) {
    const double first = d[0];
    for (double& x : d) x /= first;
  }
  // Full RBF kernel matrix K[j][i] = w(i - j) (pairwise_kernels), every row summed centre-out.
  auto weight = [&](int r) { return std::exp(-params.gamma * double(r) * double(r)); };
  std::vector<double> kernel(static_cast<std::size_t>(n) * n);
  auto k = [&](int j, int i) -> double& { return kernel[static_cast<std::size_t>(j) * n + i]; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) k(j, i) = weight(std::abs(i - j));
  }
  std::vector<double> s(n);
  for (int j = 0; j < n; ++j) {
    double numerator = k(j, j) * d[j];
    double denominator = k(j, j);
    for (int r = 1; r < n; ++r) {
      if (j - r >= 0) {
        numerator += k(j, j - r) * d[j - r];
        denominator += k(j, j - r);
      }
      if (j + r < n) {
        numerator += k(j, j + r) * d[j + r];
        denominator += k(j, j + r);
      }
    }
    s[j] = numerator / denominator;
  }
  return s;
}

/// Reference decomposition; see daemon/core/decompose.cpp for the definition both implement.
template <typename Matrix>
std::vector<int> reference_decompose(const Matrix& embeddings, const DecomposeParams& params) {
  const int num_frames = static_cast<int>(embeddings.rows());
  const int m = params.min_interval;
  std::vector<int> reversed{num_frames - 1};
  int cur = num_frames - 1;
  const int limit = params.window ? *params.window : m;
  while (cur > limit && cur >= m) {
    const int lo = params.window ? std::max(0, cur - *params.window) : 0;
    const std::vector<double> s = reference_curve(embeddings, lo, cur, params);
    const int n = cur - lo + 1;
    // All strict interior maxima (argrelextrema(s, np.greater)), filtered, latest taken.
    std::vector<int> candidates;
    for (int j = 1; j + 1 < n; ++j) {
      const int e = lo + j;
      if (s[j] > s[j - 1] && s[j] > s[j + 1] && cur - e > m && e > m) candidates.push_back(e);
    }
    if (candidates.empty()) break;
    cur = candidates.back();
    reversed.push_back(cur);
  }
  return {reversed.rbegin(), reversed.rend()};
}

}  // namespace uvd::testing
