#pragma once
/// @file The one embedding distance used everywhere (decomposition, relay, rewards, retrieval).

#include <cmath>

namespace uvd {

/// Squared L2 distance of two D-vectors, accumulated in double in a fixed order, so that every
/// part of uvd (and its tests) gets bit-identical distances for the same embeddings.
template <typename Scalar>
double squared_distance(const Scalar* a, const Scalar* b, int dim) {
  double acc[4] = {0.0, 0.0, 0.0, 0.0};
  int k = 0;
  for (; k + 4 <= dim; k += 4) {
    for (int lane = 0; lane < 4; ++lane) {
      const double diff = static_cast<double>(a[k + lane]) - static_cast<double>(b[k + lane]);
      acc[lane] += diff * diff;
    }
  }
  for (; k < dim; ++k) {
    const double diff = static_cast<double>(a[k]) - static_cast<double>(b[k]);
    acc[0] += diff * diff;
  }
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

/// L2 distance of two D-vectors; see squared_distance.
template <typename Scalar>
double distance(const Scalar* a, const Scalar* b, int dim) {
  return std::sqrt(squared_distance(a, b, dim));
}

}  // namespace uvd
