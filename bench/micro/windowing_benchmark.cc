// Windowing at the paper's scale: 4,200 trials of 250..362 frames (about 1.28 M frames of
// 108 float32 variables), 22 selected features, W = 30, S = 15; then the action
// stratification and the z-scoring of all raw frames (what the SOM/ESN stages do).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/common/random.h"
#include "core/windowing/standardizer.h"
#include "core/windowing/windowing.h"

namespace {

constexpr int kTrials = 4200;
constexpr int kVariables = 108;

struct Recording {
  nicobench::MatrixXf frames;
  std::vector<std::int64_t> start, length;
  std::vector<std::int32_t> phase, action, grasp;
};

const Recording& TheRecording() {
  static const Recording recording = [] {
    Recording r;
    std::int64_t total = 0;
    for (int t = 0; t < kTrials; ++t) {
      r.start.push_back(total);
      r.length.push_back(250 + (t * 53) % 113);
      total += r.length.back();
    }
    r.frames.resize(kVariables, total);
    r.phase.resize(total);
    r.action.resize(total);
    r.grasp.resize(total);
#pragma omp parallel for num_threads(2) schedule(static)
    for (int t = 0; t < kTrials; ++t) {
      nicobench::Rng rng(2, static_cast<std::uint64_t>(t));
      for (std::int64_t f = r.start[t]; f < r.start[t] + r.length[t]; ++f) {
        for (int i = 0; i < kVariables; ++i) r.frames(i, f) = static_cast<float>(rng.Uniform());
        r.phase[f] = static_cast<std::int32_t>((f - r.start[t]) * 6 / r.length[t]);
        r.action[f] = t % 7;
        r.grasp[f] = t % 6;
      }
    }
    return r;
  }();
  return recording;
}

// 22 rows spread over the candidate groups, like the selected arm + hand features.
std::vector<int> SelectedRows() {
  return {12, 13, 14, 15, 16, 17, 33, 34, 35, 45, 46, 47, 48, 49, 53, 56, 62, 66, 70, 74, 88, 91};
}

void BM_MakeWindows(benchmark::State& state) {
  const Recording& r = TheRecording();
  const std::vector<int> rows = SelectedRows();
  const nicobench::Parallelism parallelism(static_cast<int>(state.range(0)));
  Eigen::Index windows = 0;
  for (auto _ : state) {
    const auto w = nicobench::windowing::MakeWindows(r.frames, rows, {r.start, r.length},
                                                     {r.phase, r.action, r.grasp}, {}, parallelism);
    windows = w.size();
    benchmark::DoNotOptimize(w.features.data());
  }
  state.counters["windows"] = static_cast<double>(windows);
  state.SetItemsProcessed(state.iterations() * r.frames.cols());
}
BENCHMARK(BM_MakeWindows)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StratifyByAction(benchmark::State& state) {
  const Recording& r = TheRecording();
  const auto w = nicobench::windowing::MakeWindows(r.frames, SelectedRows(), {r.start, r.length},
                                                   {r.phase, r.action, r.grasp}, {},
                                                   nicobench::Parallelism(2));
  for (auto _ : state) {
    auto kept = nicobench::windowing::StratifyByAction(w.action, 7);
    benchmark::DoNotOptimize(kept.data());
  }
  state.SetItemsProcessed(state.iterations() * w.size());
}
BENCHMARK(BM_StratifyByAction)->Unit(benchmark::kMillisecond);

// Z-scoring all raw frames of the 22 selected rows (gather + standardise in one pass).
void BM_StandardizeRawFrames(benchmark::State& state) {
  const Recording& r = TheRecording();
  const std::vector<int> rows = SelectedRows();
  const nicobench::windowing::Standardizer standardizer(nicobench::VectorXd::Constant(22, 0.5),
                                                        nicobench::VectorXd::Constant(22, 0.29));
  for (auto _ : state) {
    auto z = standardizer.TransformRows(r.frames, rows,
                                        nicobench::Parallelism(static_cast<int>(state.range(0))));
    benchmark::DoNotOptimize(z.data());
  }
  state.SetItemsProcessed(state.iterations() * r.frames.cols());
}
// The same into a preallocated output: the kernel without the 113 MB allocation.
void BM_StandardizeRawFramesInto(benchmark::State& state) {
  const Recording& r = TheRecording();
  const std::vector<int> rows = SelectedRows();
  const nicobench::windowing::Standardizer standardizer(nicobench::VectorXd::Constant(22, 0.5),
                                                        nicobench::VectorXd::Constant(22, 0.29));
  nicobench::MatrixXf z(22, r.frames.cols());
  const nicobench::Parallelism parallelism(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    standardizer.TransformRowsInto(r.frames, rows, z, parallelism);
    benchmark::DoNotOptimize(z.data());
  }
  state.SetItemsProcessed(state.iterations() * r.frames.cols());
}
BENCHMARK(BM_StandardizeRawFramesInto)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_StandardizeRawFrames)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
