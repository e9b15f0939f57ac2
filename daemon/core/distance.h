#pragma once
/// @file The one embedding distance used everywhere (decomposition, relay, rewards, retrieval).
///
/// Sums run over 64 independent lanes (4 x 16) in a fixed order (no FMA contraction), so results
/// are bit-identical whichever instruction set the machine picks, and identical across every part
/// of uvd and its tests for the same embeddings.

#include <cmath>

namespace uvd {

/// Squared L2 distance of two float vectors of `dim` values (float lanes, combined in double).
double squared_distance(const float* a, const float* b, int dim);
/// Squared L2 distance of two double vectors of `dim` values.
double squared_distance(const double* a, const double* b, int dim);
/// Squared L2 norm of a float vector, summed like squared_distance.
double squared_norm(const float* a, int dim);
/// Squared L2 norm of a double vector, summed like squared_distance.
double squared_norm(const double* a, int dim);

/// L2 distance of two vectors; see squared_distance.
template <typename Scalar>
double distance(const Scalar* a, const Scalar* b, int dim) {
  return std::sqrt(squared_distance(a, b, dim));
}

}  // namespace uvd
