// SOM kernels at the paper's sizes: BMU search throughput for the A-SOM (35x35, d = 13)
// and H-SOM (18x18, d = 9), and a full A-SOM training of 10 epochs over 61,523 windows
// (the paper's stratified window count) with the batch and the online trainer.
// The last argument is the thread count, so 1 and 2 threads run side by side.
// Data: synthetic z-scored windows (a mixture of 27 Gaussian blobs, one per "phase").
#include <benchmark/benchmark.h>

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/common/random.h"
#include "core/som/batch_trainer.h"
#include "core/som/bmu_search.h"
#include "core/som/online_trainer.h"
#include "core/som/som_init.h"

namespace {

using nicobench::MatrixXf;
using nicobench::Parallelism;
namespace som = nicobench::som;

constexpr int kWindows = 61523;

MatrixXf SyntheticWindows(int dim, int n) {
  nicobench::Rng rng(1234, static_cast<std::uint64_t>(dim));
  constexpr int kClusters = 27;
  MatrixXf centres(dim, kClusters);
  for (int c = 0; c < kClusters; ++c) {
    for (int f = 0; f < dim; ++f) centres(f, c) = static_cast<float>(rng.Normal());
  }
  MatrixXf x(dim, n);
  for (int i = 0; i < n; ++i) {
    const int c = static_cast<int>(rng.UniformInt(kClusters));
    for (int f = 0; f < dim; ++f) {
      x(f, i) = centres(f, c) + 0.4f * static_cast<float>(rng.Normal());
    }
  }
  return x;
}

// Args: side (map is side x side), d, threads.
void BM_BmuSearch(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const int dim = static_cast<int>(state.range(1));
  const Parallelism parallelism(static_cast<int>(state.range(2)));
  const MatrixXf x = SyntheticWindows(dim, kWindows);
  const som::SomMap map = som::RandomSampleInit(som::SomGrid(side, side), x, 1);
  som::BmuResult warm = som::FindBmus(map, x, parallelism);
  for (auto _ : state) {
    som::BmuResult result = som::FindBmus(map, x, parallelism);
    benchmark::DoNotOptimize(result.bmu.data());
  }
  state.SetItemsProcessed(state.iterations() * kWindows);
  state.counters["threads"] = parallelism.num_threads();
}
BENCHMARK(BM_BmuSearch)
    ->ArgNames({"side", "d", "threads"})
    ->Args({35, 13, 1})
    ->Args({35, 13, 2})
    ->Args({18, 9, 1})
    ->Args({18, 9, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Args: threads. 10 epochs, no per-epoch history; kArm: the A-SOM 35x35 on 13 features,
// else the H-SOM 18x18 on 9 (3 chunks of neurons, which the online trainer keeps on one
// thread: online_trainer.h).
template <som::Algorithm kAlgorithm, bool kArm>
void BM_TrainSom(benchmark::State& state) {
  const Parallelism parallelism(static_cast<int>(state.range(0)));
  const MatrixXf x = SyntheticWindows(kArm ? 13 : 9, kWindows);
  som::SomConfig config = kArm ? som::ArmSomConfig(kAlgorithm) : som::HandSomConfig(kAlgorithm);
  config.record_history = false;
  for (auto _ : state) {
    som::TrainedSom trained = som::TrainSom(x, config, parallelism);
    benchmark::DoNotOptimize(trained.map.codebook().data());
  }
  state.SetItemsProcessed(state.iterations() * kWindows * config.epochs);
  state.counters["threads"] = parallelism.num_threads();
}
BENCHMARK(BM_TrainSom<som::Algorithm::kBatch, true>)
    ->Name("BM_TrainArmSomBatch")
    ->ArgNames({"threads"})
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrainSom<som::Algorithm::kOnline, true>)
    ->Name("BM_TrainArmSomOnline")
    ->ArgNames({"threads"})
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrainSom<som::Algorithm::kOnline, false>)
    ->Name("BM_TrainHandSomOnline")
    ->ArgNames({"threads"})
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The online trainer updating the cutoff disc's whole bounding rectangle (zero coefficients
// outside the disc): the same codebook, so the ratio to BM_TrainArmSomOnline is the disc's
// saving. NICOBENCH_ISA=v3|v4 picks the kernels of both.
void BM_TrainArmSomOnlineRectangle(benchmark::State& state) {
  const MatrixXf x = SyntheticWindows(13, kWindows);
  som::SomConfig config = som::ArmSomConfig(som::Algorithm::kOnline);
  config.record_history = false;
  const som::OnlineTrainer trainer(config, som::internal::OnlineShortcuts{.disc_runs = false});
  for (auto _ : state) {
    som::TrainedSom trained = trainer.Train(x, Parallelism(1));
    benchmark::DoNotOptimize(trained.map.codebook().data());
  }
  state.SetItemsProcessed(state.iterations() * kWindows * config.epochs);
}
BENCHMARK(BM_TrainArmSomOnlineRectangle)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
