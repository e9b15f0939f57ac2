/// @file PyTorch's antialiased separable resampling (UpSampleKernel.cpp, *_aa) with OpenCV mats.

#include "daemon/encode/resize.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace uvd::encode {
namespace {

/// Contributions to one output pixel: input pixels first..first+weights.size()-1.
struct Taps {
  int first = 0;
  std::vector<float> weights;
};

double filter(Interpolation interpolation, double x) {
  x = std::abs(x);
  if (interpolation == Interpolation::kBilinear) return x < 1.0 ? 1.0 - x : 0.0;
  constexpr double a = -0.5;
  if (x < 1.0) return ((a + 2.0) * x - (a + 3.0)) * x * x + 1.0;
  if (x < 2.0) return (((x - 5.0) * x + 8.0) * x - 4.0) * a;
  return 0.0;
}

// Taps for outputs [begin, end) of a 1-D resize from in_size to out_size.
std::vector<Taps> compute_taps(int in_size, int out_size, int begin, int end,
                               Interpolation interpolation) {
  const double interp_size = interpolation == Interpolation::kBilinear ? 2.0 : 4.0;
  const double scale = static_cast<double>(in_size) / out_size;
  const double support = scale >= 1.0 ? interp_size * 0.5 * scale : interp_size * 0.5;
  const double invscale = scale >= 1.0 ? 1.0 / scale : 1.0;
  std::vector<Taps> taps;
  taps.reserve(static_cast<std::size_t>(end - begin));
  for (int i = begin; i < end; ++i) {
    const double center = scale * (i + 0.5);
    const int xmin = std::max(static_cast<int>(center - support + 0.5), 0);
    const int xmax = std::min(static_cast<int>(center + support + 0.5), in_size);
    Taps t;
    t.first = xmin;
    double total = 0.0;
    std::vector<double> w;
    for (int j = xmin; j < xmax; ++j) {
      w.push_back(filter(interpolation, (j - center + 0.5) * invscale));
      total += w.back();
    }
    for (const double v : w) t.weights.push_back(static_cast<float>(total != 0.0 ? v / total : v));
    taps.push_back(std::move(t));
  }
  return taps;
}

}  // namespace

cv::Mat resize_antialiased(const cv::Mat& src, int out_width, int out_height,
                           Interpolation interpolation, const cv::Rect& roi) {
  if (src.empty() || src.type() != CV_32FC3)
    throw std::invalid_argument("resize: expected a non-empty CV_32FC3 image");
  if (out_width < 1 || out_height < 1)
    throw std::invalid_argument("resize: output size must be positive");
  if (roi.x < 0 || roi.y < 0 || roi.width < 1 || roi.height < 1 || roi.x + roi.width > out_width ||
      roi.y + roi.height > out_height)
    throw std::invalid_argument("resize: region of interest outside the output image");

  const auto cols = compute_taps(src.cols, out_width, roi.x, roi.x + roi.width, interpolation);
  const auto rows = compute_taps(src.rows, out_height, roi.y, roi.y + roi.height, interpolation);
  const int row_begin = rows.front().first;
  const int row_end = rows.back().first + static_cast<int>(rows.back().weights.size());

  // Horizontal pass over the input rows the vertical pass needs.
  cv::Mat horizontal(row_end - row_begin, roi.width, CV_32FC3);
  for (int y = row_begin; y < row_end; ++y) {
    const auto* in = src.ptr<cv::Vec3f>(y);
    auto* out = horizontal.ptr<cv::Vec3f>(y - row_begin);
    for (int x = 0; x < roi.width; ++x) {
      const Taps& t = cols[static_cast<std::size_t>(x)];
      const cv::Vec3f* p = in + t.first;
      float r = 0, g = 0, b = 0;
      for (std::size_t k = 0; k < t.weights.size(); ++k) {
        const float w = t.weights[k];
        r += p[k][0] * w;
        g += p[k][1] * w;
        b += p[k][2] * w;
      }
      out[x] = {r, g, b};
    }
  }

  // Vertical pass.
  cv::Mat dst(roi.height, roi.width, CV_32FC3);
  const int values = roi.width * 3;
  for (int y = 0; y < roi.height; ++y) {
    const Taps& t = rows[static_cast<std::size_t>(y)];
    auto* out = dst.ptr<float>(y);
    std::fill(out, out + values, 0.0f);
    for (std::size_t k = 0; k < t.weights.size(); ++k) {
      const float w = t.weights[k];
      const auto* in = horizontal.ptr<float>(t.first - row_begin + static_cast<int>(k));
      for (int v = 0; v < values; ++v) out[v] += in[v] * w;
    }
  }
  return dst;
}

}  // namespace uvd::encode
