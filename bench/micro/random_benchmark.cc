// Draw rate of the seeded generator, which every stage uses.
#include <benchmark/benchmark.h>

#include "core/common/random.h"

namespace {

void BM_RngUniform(benchmark::State& state) {
  nicobench::Rng rng(0, 0);
  double sum = 0;
  for (auto _ : state) {
    sum += rng.Uniform();
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RngUniform);

void BM_RngNormal(benchmark::State& state) {
  nicobench::Rng rng(0, 0);
  double sum = 0;
  for (auto _ : state) {
    sum += rng.Normal();
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RngNormal);

}  // namespace
