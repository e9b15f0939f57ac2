/// @file Lane-parallel squared distances: on x86-64 compiled for AVX-512, AVX2 and the baseline
/// (picked at load time), elsewhere (aarch64 robot computers) for the target's baseline only.

#include "daemon/core/distance.h"

#include <cstring>

namespace uvd {
namespace {

// Four 16-wide accumulators: 64 independent lane sums, enough to hide the add latency.
typedef float Float16 __attribute__((vector_size(16 * sizeof(float))));
typedef double Double16 __attribute__((vector_size(16 * sizeof(double))));
template <typename Scalar>
struct Wide;
template <>
struct Wide<float> {
  using type = Float16;
};
template <>
struct Wide<double> {
  using type = Double16;
};
template <typename Scalar>
using Vec16 = typename Wide<Scalar>::type;
constexpr int kWidth = 16;
constexpr int kAccumulators = 4;

template <typename Scalar>
__attribute__((always_inline)) inline Vec16<Scalar> load(const Scalar* p) {
  Vec16<Scalar> v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

template <typename Scalar, bool kDifference>
__attribute__((always_inline)) inline double lane_sum(const Scalar* a, const Scalar* b, int dim) {
  Vec16<Scalar> acc[kAccumulators] = {};
  int k = 0;
  for (; k + kWidth * kAccumulators <= dim; k += kWidth * kAccumulators) {
    for (int q = 0; q < kAccumulators; ++q) {
      Vec16<Scalar> x = load(a + k + q * kWidth);
      if (kDifference) x -= load(b + k + q * kWidth);
      acc[q] += x * x;
    }
  }
  // Fixed-order combination: accumulators, then lanes pairwise, then the tail.
  const Vec16<Scalar> folded = (acc[0] + acc[1]) + (acc[2] + acc[3]);
  double pair[kWidth];
  for (int lane = 0; lane < kWidth; ++lane) pair[lane] = static_cast<double>(folded[lane]);
  for (int width = kWidth / 2; width >= 1; width /= 2) {
    for (int lane = 0; lane < width; ++lane) pair[lane] += pair[lane + width];
  }
  double tail = 0.0;
  for (; k < dim; ++k) {
    const double x = kDifference ? static_cast<double>(a[k] - b[k]) : static_cast<double>(a[k]);
    tail += x * x;
  }
  return pair[0] + tail;
}

}  // namespace

// The lane order, and so the result, is the same in every clone and on every architecture.
#if defined(__x86_64__)
#define UVD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define UVD_CLONES
#endif

UVD_CLONES double squared_distance(const float* a, const float* b, int dim) {
  return lane_sum<float, true>(a, b, dim);
}

UVD_CLONES double squared_distance(const double* a, const double* b, int dim) {
  return lane_sum<double, true>(a, b, dim);
}

UVD_CLONES double squared_norm(const float* a, int dim) {
  return lane_sum<float, false>(a, nullptr, dim);
}

UVD_CLONES double squared_norm(const double* a, int dim) {
  return lane_sum<double, false>(a, nullptr, dim);
}

}  // namespace uvd
