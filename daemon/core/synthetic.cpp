/// @file Synthetic demonstration embeddings.

#include "daemon/core/synthetic.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace uvd {

SyntheticDemo synthetic_demo(const SyntheticDemoParams& params) {
  auto require = [](bool ok, const char* field, const char* reason) {
    if (!ok) throw std::invalid_argument(std::string(field) + ": " + reason);
  };
  require(params.num_subtasks >= 1, "num_subtasks", "must be >= 1");
  require(params.frames_per_subtask >= 2, "frames_per_subtask", "must be >= 2");
  require(params.pause_frames >= 0 && params.pause_frames < params.frames_per_subtask,
          "pause_frames", "must be >= 0 and below frames_per_subtask");
  require(params.dim >= 1, "dim", "must be >= 1");
  require(params.noise >= 0.0 && std::isfinite(params.noise), "noise", "must be >= 0");

  std::mt19937_64 rng(params.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd anchors(params.num_subtasks + 1, params.dim);
  for (Eigen::Index k = 0; k < anchors.size(); ++k) anchors.data()[k] = normal(rng);

  SyntheticDemo demo;
  demo.embeddings.resize(static_cast<Eigen::Index>(params.num_subtasks) * params.frames_per_subtask,
                         params.dim);
  const int moving = params.frames_per_subtask - params.pause_frames;
  int row = 0;
  for (int k = 0; k < params.num_subtasks; ++k) {
    for (int t = 0; t < params.frames_per_subtask; ++t, ++row) {
      const double x = std::min(1.0, static_cast<double>(t + 1) / moving);
      const double progress = 0.5 - 0.5 * std::cos(M_PI * x);  // ease in, ease out
      for (int c = 0; c < params.dim; ++c) {
        const double value = anchors(k, c) + progress * (anchors(k + 1, c) - anchors(k, c));
        demo.embeddings(row, c) = static_cast<float>(value + params.noise * normal(rng));
      }
    }
    demo.completions.push_back(k * params.frames_per_subtask + moving - 1);
  }
  return demo;
}

}  // namespace uvd
