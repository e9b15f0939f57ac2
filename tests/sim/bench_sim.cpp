/// @file Simulator speed: control steps per second (40 physics steps of 1/600 s each), with and
/// without rendering the 224 x 224 camera frame, measured side by side.

#include <benchmark/benchmark.h>

#include "sim/expert.h"
#include "sim/kitchen_env.h"
#include "sim/renderer.h"

namespace {

using uvd::sim::KitchenEnv;
using uvd::sim::Renderer;
using uvd::sim::ScriptedExpert;

void run(benchmark::State& state, bool render, int side) {
  KitchenEnv env;
  std::unique_ptr<Renderer> renderer;
  if (render) renderer = std::make_unique<Renderer>(env.model(), side, side);
  std::uint64_t seed = 0;
  env.reset(seed);
  auto expert = std::make_unique<ScriptedExpert>(uvd::sim::default_task_set(), seed);
  for (auto _ : state) {
    if (expert->done()) {
      env.reset(++seed);
      expert = std::make_unique<ScriptedExpert>(uvd::sim::default_task_set(), seed);
    }
    if (renderer) benchmark::DoNotOptimize(renderer->render(env.model(), env.data()).data);
    env.step(expert->act(env));
  }
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_ControlStepPhysicsOnly(benchmark::State& state) { run(state, false, 0); }
void BM_ControlStepRender224(benchmark::State& state) { run(state, true, 224); }
void BM_ControlStepRender448(benchmark::State& state) { run(state, true, 448); }

BENCHMARK(BM_ControlStepPhysicsOnly)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();
BENCHMARK(BM_ControlStepRender224)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();
BENCHMARK(BM_ControlStepRender448)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
