// Trials per second of the dataset generator: one trial at a time in this process
// (state machine + IK + physics + logging), and GenerateTrials with 1 and 2 worker
// processes (wall time, so the 2-worker speed-up shows).
#include <benchmark/benchmark.h>

#include "sim/generator/generator.h"
#include "sim/generator/trial_runner.h"

namespace nicobench::sim {
namespace {

void BM_TrialRunner(benchmark::State& state) {
  TrialRunner runner(DefaultRobotModel(), TrialRunnerOptions{});
  std::int64_t trial = 0, frames = 0;
  for (auto _ : state) {
    const TrialResult result = runner.Run(1, trial++);
    frames += result.length();
    benchmark::DoNotOptimize(result.frames.data());
  }
  state.SetItemsProcessed(trial);
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["frames/trial"] = static_cast<double>(frames) / static_cast<double>(trial);
}
BENCHMARK(BM_TrialRunner)->Unit(benchmark::kMillisecond);

// 14 trials (2 of every action) per iteration across state.range(0) worker processes.
void BM_GenerateTrials(benchmark::State& state) {
  GenerateOptions options;
  options.seed = 1;
  options.workers = static_cast<int>(state.range(0));
  options.progress = false;
  const std::int64_t per_iteration = 14;
  std::int64_t begin = 0, frames = 0, trials = 0;
  for (auto _ : state) {
    options.trials = begin + per_iteration;
    GenerateTrials(DefaultRobotModel(), options, begin, begin + per_iteration,
                   [&frames](TrialResult&& r) { frames += r.length(); });
    begin += per_iteration;
    trials += per_iteration;
  }
  state.SetItemsProcessed(trials);
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GenerateTrials)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace nicobench::sim
