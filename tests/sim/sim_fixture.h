#pragma once
/// @file What the simulator's tests share: one kitchen and a small renderer per test process
/// (one GL context per process), and a pixel difference count.

#include <opencv2/core.hpp>

#include "sim/kitchen_env.h"
#include "sim/renderer.h"

namespace uvd::sim::testing {

/// One environment and a 96 x 96 renderer shared by the tests of a process.
struct Shared {
  KitchenEnv env;
  Renderer renderer{env.model(), 96, 96};
};

/// The process's Shared (made on first use).
inline Shared& shared() {
  static Shared s;
  return s;
}

/// Pixels whose summed absolute RGB difference between `a` and `b` exceeds `threshold`.
inline int changed_pixels(const cv::Mat& a, const cv::Mat& b, int threshold) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  int count = 0;
  for (int y = 0; y < diff.rows; ++y) {
    for (int x = 0; x < diff.cols; ++x) {
      const cv::Vec3b& p = diff.at<cv::Vec3b>(y, x);
      if (p[0] + p[1] + p[2] > threshold) ++count;
    }
  }
  return count;
}

}  // namespace uvd::sim::testing
