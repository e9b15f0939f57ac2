/// @file Decomposition speed: the linear-time core against the O(L^2) reference, side by side.
/// Run: build/bin/bench_decompose  (figures in the README and the closing note).

#include <benchmark/benchmark.h>

#include <map>

#include "daemon/core/decompose.h"
#include "daemon/core/synthetic.h"
#include "tests/core/reference_decompose.h"

namespace uvd {
namespace {

// A demo of `frames` frames x 1024 dims with one subtask every ~44 frames (16 for 698 frames,
// like the paper's 23 s in-the-wild video).
const Embeddings& demo(int frames) {
  static std::map<int, Embeddings> cache;
  auto it = cache.find(frames);
  if (it == cache.end()) {
    SyntheticDemoParams p;
    p.frames_per_subtask = 44;
    p.num_subtasks = (frames + p.frames_per_subtask - 1) / p.frames_per_subtask;
    p.pause_frames = 6;
    p.dim = 1024;
    p.noise = 0.02;
    p.seed = 7;
    it = cache.emplace(frames, synthetic_demo(p).embeddings.topRows(frames)).first;
  }
  return it->second;
}

void BM_Linear(benchmark::State& state) {
  const Embeddings& e = demo(static_cast<int>(state.range(0)));
  std::size_t subgoals = 0;
  for (auto _ : state) {
    const auto result = decompose(e, DecomposeParams{});
    subgoals = result.size();
    benchmark::DoNotOptimize(result.data());
  }
  state.counters["subgoals"] = static_cast<double>(subgoals);
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(e.rows()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Reference(benchmark::State& state) {
  const Embeddings& e = demo(static_cast<int>(state.range(0)));
  std::size_t subgoals = 0;
  for (auto _ : state) {
    const auto result = testing::reference_decompose(e, DecomposeParams{});
    subgoals = result.size();
    benchmark::DoNotOptimize(result.data());
  }
  state.counters["subgoals"] = static_cast<double>(subgoals);
}

BENCHMARK(BM_Reference)->Arg(698)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Linear)->Arg(698)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Linear)->Arg(108000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace uvd

BENCHMARK_MAIN();
