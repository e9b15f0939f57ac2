#pragma once
/// @file A synthetic demonstration for the policy's tests (no simulator, no encoder).

#include <cstdint>

#include "clients/policy/demo_dataset.h"

namespace uvd::policy::testing {

// A demonstration of T frames with piecewise-constant-velocity embeddings (three segments).
inline EmbeddedEpisode synthetic_demo(int frames, std::uint64_t seed) {
  EmbeddedEpisode demo;
  demo.folder = "synthetic";
  demo.order = {"microwave"};
  demo.seed = seed;
  demo.embeddings = Embeddings::Zero(frames, 8);
  for (int t = 0; t < frames; ++t) {
    const int segment = 3 * t / frames;
    demo.embeddings(t, segment) = static_cast<float>(t - segment * (frames / 3));
  }
  demo.actions = FrameMatrix::Random(frames, 4);
  demo.proprio = FrameMatrix::Random(frames, 8);
  demo.completions = {frames / 3, 2 * frames / 3};
  return demo;
}

}  // namespace uvd::policy::testing
