// ESN kernels: lockstep reservoir steps (N = 300, 1000; 1 and 2 threads), the training
// pass with X^T X accumulation, the ridge solve, and the streaming recogniser's latency.
// Sizes follow the paper: 31-D inputs (ctx-all), ~62 steps per trial, A-SOM 35x35x13,
// H-SOM 18x18x9.
#include <benchmark/benchmark.h>
#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "core/common/isa.h"
#include "core/common/random.h"
#include "core/esn/phase_recognizer.h"
#include "core/esn/prediction_statistics.h"
#include "core/esn/primitive_stream.h"
#include "core/esn/simd_kernels.h"
#include "core/esn/squared_distance.h"
#include "core/esn/state_collection.h"

namespace {

using namespace nicobench;
using namespace nicobench::esn;

constexpr int kDims = 31;
constexpr int kSteps = 62;

// A map of k neurons with N(0, 1) weights and identity z-scoring.
SomCodebook RandomSom(Rng& rng, int d, int k) {
  SomCodebook s;
  s.codebook.resize(d, k);
  for (int i = 0; i < s.codebook.size(); ++i) s.codebook.data()[i] = static_cast<float>(rng.Normal());
  s.mean = VectorXf::Zero(d);
  s.stddev = VectorXf::Ones(d);
  return s;
}

struct Data {
  std::vector<MatrixXf> inputs;
  std::vector<std::vector<int>> labels;
  std::vector<SequenceRef> refs;
};

Data MakeData(int trials) {
  Data d;
  Rng rng(1, 0);
  for (int i = 0; i < trials; ++i) {
    const int steps = kSteps - 3 + static_cast<int>(rng.UniformInt(7));
    MatrixXf u(kDims, steps);
    for (int k = 0; k < u.size(); ++k) u.data()[k] = static_cast<float>(rng.Normal());
    std::vector<int> l(steps);
    for (int& x : l) x = static_cast<int>(rng.UniformInt(kPhaseCount));
    d.inputs.push_back(std::move(u));
    d.labels.push_back(std::move(l));
  }
  for (int i = 0; i < trials; ++i) d.refs.push_back({&d.inputs[i], &d.labels[i]});
  return d;
}

Reservoir MakeReservoir(int units, int dims) {
  ReservoirConfig c;
  c.units = units;
  c.spectral_radius = 0.9;
  c.seed = 1;
  return Reservoir::Create(c, dims);
}

std::int64_t TotalSteps(const Data& d) {
  std::int64_t n = 0;
  for (const MatrixXf& u : d.inputs) n += u.cols();
  return n;
}

// Reservoir steps only (Eqs. 2-3 in lockstep, no readout work): steps/s over all trials.
void BM_LockstepReservoirSteps(benchmark::State& state) {
  const int units = static_cast<int>(state.range(0));
  const Parallelism p(static_cast<int>(state.range(1)));
  const Data d = MakeData(512);
  const Reservoir r = MakeReservoir(units, kDims);
  LockstepOptions o;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CollectStates(r, d.refs, o, p).size());
  }
  state.SetItemsProcessed(state.iterations() * TotalSteps(d));
  state.counters["units"] = units;
}
BENCHMARK(BM_LockstepReservoirSteps)
    ->ArgsProduct({{300, 1000}, {1, 2}})
    ->ArgNames({"N", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The training pass: lockstep steps + X^T X / X^T Y accumulation (double SYRK).
void BM_StateCollectionTraining(benchmark::State& state) {
  const int units = static_cast<int>(state.range(0));
  const Parallelism p(static_cast<int>(state.range(1)));
  const Data d = MakeData(512);
  const Reservoir r = MakeReservoir(units, kDims);
  LockstepOptions o;
  for (auto _ : state) {
    RidgeAccumulator acc = CollectRidgeStatistics(r, d.refs, kPhaseCount, true, o, p);
    benchmark::DoNotOptimize(acc.samples());
  }
  state.SetItemsProcessed(state.iterations() * TotalSteps(d));
}
BENCHMARK(BM_StateCollectionTraining)
    ->ArgsProduct({{300, 1000}, {1, 2}})
    ->ArgNames({"N", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Both readouts' training statistics (N = 300, 1000; 1 and 2 threads; H = 5 horizons of 22
// rows, the readout on [x; u]). arg fused = 0: the earlier way, the recognition pass
// (CollectRidgeStatistics) and then a second lockstep pass with an all-double accumulator
// of the N + D + 1 extended features; 1: one pass (CollectTrainingStatistics, the shared
// X^T X) and the assembly of the prediction's normal equations; 2: the recognition pass
// alone, what the ESN stage pays without prediction.
void BM_PredictionTraining(benchmark::State& state) {
  const int units = static_cast<int>(state.range(0));
  const bool fused = state.range(1) == 1;
  const bool recognition_only = state.range(1) == 2;
  const Parallelism p(static_cast<int>(state.range(2)));
  const int horizon = kDefaultHorizon, targets = 22, outputs = horizon * targets;
  const Data d = MakeData(512);
  const Reservoir r = MakeReservoir(units, kDims);
  LockstepOptions o;
  for (auto _ : state) {
    if (fused) {
      TrainingStatistics stats = CollectTrainingStatistics(
          r, d.refs, kPhaseCount, true, {targets, horizon, true}, o, p);
      benchmark::DoNotOptimize(stats.PredictionEquations().xtx_lower().data());
      benchmark::DoNotOptimize(stats.phase.xtx_lower().data());
      continue;
    }
    RidgeAccumulator phase = CollectRidgeStatistics(r, d.refs, kPhaseCount, true, o, p);
    benchmark::DoNotOptimize(phase.xtx_lower().data());
    if (recognition_only) continue;
    const std::vector<std::vector<int>> groups = LockstepGroups(d.refs, o.batch_size);
    std::vector<RidgeAccumulator> partial;
    for (int g = 0; g < kLockstepGroups; ++g) {
      partial.emplace_back(units + kDims, outputs, true, 256, XtxPrecision::kDouble);
    }
#pragma omp parallel for schedule(dynamic, 1) num_threads(p.num_threads())
    for (int g = 0; g < kLockstepGroups; ++g) {
      VectorXf y(outputs), sample(units + kDims);
      RunLockstep(r, d.refs, groups[g], o.batch_size,
                  [&](int t, int active, const float* z, const int* seq) {
                    if (t < o.warmup_steps) return;
                    for (int j = 0; j < active; ++j) {
                      const MatrixXf& u = *d.refs[seq[j]].inputs;
                      if (t + horizon >= u.cols()) continue;
                      for (int h = 1; h <= horizon; ++h) {
                        y.segment((h - 1) * targets, targets) = u.col(t + h).head(targets);
                      }
                      const float* column = z + static_cast<long>(j) * r.column_stride();
                      std::copy_n(column, units, sample.data());
                      std::copy_n(column + r.input_row(), kDims, sample.data() + units);
                      partial[g].AddTarget(sample.data(), y.data());
                    }
                  });
      partial[g].Flush();
    }
    for (int g = 1; g < kLockstepGroups; ++g) partial[0].Merge(partial[g]);
    benchmark::DoNotOptimize(partial[0].xtx_lower().data());
  }
  state.SetItemsProcessed(state.iterations() * TotalSteps(d));
}
BENCHMARK(BM_PredictionTraining)
    ->ArgsProduct({{300, 1000}, {0, 1, 2}, {1, 2}})
    ->ArgNames({"N", "fused", "threads"})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

// X^T X and X^T Y of 4,096 samples (16 blocks of 256), the two precisions side by side:
// arg 1 = 0 kDouble (double SYRK, Eigen), 1 kMixed (float fixed-order Gram blocks summed
// in double). GFLOP/s counts F^2 multiply-adds x 2 / 2 (the lower triangle) per sample.
void BM_XtxAccumulation(benchmark::State& state) {
  const int units = static_cast<int>(state.range(0));
  const XtxPrecision precision = state.range(1) == 0 ? XtxPrecision::kDouble : XtxPrecision::kMixed;
  constexpr int kSamples = 4096;
  Rng rng(4, 0);
  MatrixXf x(units, kSamples);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.Uniform(-1, 1));
  for (auto _ : state) {
    RidgeAccumulator acc(units, kPhaseCount, true, 256, precision);
    for (int s = 0; s < kSamples; ++s) acc.Add(x.col(s).data(), s % kPhaseCount);
    acc.Flush();
    benchmark::DoNotOptimize(acc.xtx_lower().data());
  }
  const double f = units + 1;
  state.counters["GFLOP/s"] = benchmark::Counter(f * f * kSamples * state.iterations(),
                                                 benchmark::Counter::kIsRate,
                                                 benchmark::Counter::kIs1000);
}
BENCHMARK(BM_XtxAccumulation)
    ->ArgsProduct({{300, 1000}, {0, 1}})
    ->ArgNames({"N", "mixed"})
    ->Unit(benchmark::kMillisecond);

// The dispatched kernels, v3 (AVX2) and v4 (AVX-512) copies side by side in one binary.
// arg isa: 3 or 4 (v4 is skipped on a CPU without AVX-512).
bool SkipUnlessIsa(benchmark::State& state, int isa) {
  if (isa == 4 && !(CpuHasV4() && BuildHasV4Kernels())) {
    state.SkipWithError("no AVX-512 on this CPU or build");
    return true;
  }
  return false;
}

// One 256-sample Gram block of N = 1000 + bias (m 1008): F^2 x 256 flops (lower half x 2).
void BM_GramBlockKernel(benchmark::State& state) {
  const int isa = static_cast<int>(state.range(0));
  if (SkipUnlessIsa(state, isa)) return;
  const int n = 1001, lda = 1008, k = 256;
  Rng rng(5, 0);
  MatrixXf a = MatrixXf::Zero(lda, k);
  for (int p = 0; p < k; ++p) {
    for (int i = 0; i < n; ++i) a(i, p) = static_cast<float>(rng.Uniform(-1, 1));
  }
  MatrixXd c = MatrixXd::Zero(n, n);
  std::vector<float> work(v3::GramWorkspace(n, k));
#if defined(NICOBENCH_HAVE_V4_KERNELS)
  work.resize(std::max(work.size(), static_cast<std::size_t>(v4::GramWorkspace(n, k))));
#endif
  for (auto _ : state) {
#if defined(NICOBENCH_HAVE_V4_KERNELS)
    if (isa == 4) {
      v4::AddGramLower(a.data(), lda, n, k, c.data(), n, work.data());
      continue;
    }
#endif
    v3::AddGramLower(a.data(), lda, n, k, c.data(), n, work.data());
  }
  benchmark::DoNotOptimize(c.data());
  state.counters["GFLOP/s"] =
      benchmark::Counter(double(n) * n * k * state.iterations(), benchmark::Counter::kIsRate,
                         benchmark::Counter::kIs1000);
}
BENCHMARK(BM_GramBlockKernel)->Arg(3)->Arg(4)->ArgName("isa")->Unit(benchmark::kMillisecond);

// The reservoir's sparse matrix for the CSR benchmarks: W = [W_res | W_in], N = 1000 at
// 10 % plus 31 dense input columns, in column blocks of block_cols (0: one block, the
// earlier unblocked layout).
CsrMatrix ReservoirCsr(int block_cols) {
  const Reservoir r = MakeReservoir(1000, kDims);
  MatrixXf w = MatrixXf::Zero(1000, 1000 + kDims);
  w.leftCols(1000) = r.w_res();
  w.rightCols(kDims) = r.w_in();
  return ToCsr(w.data(), 1000, 1000, 1000 + kDims, block_cols);
}

// The panel kernel for one lockstep step of 64 trials; 2 x nnz x 64 flops. arg isa: 3 or
// 4; arg block: columns per CSR block (0: unblocked, the earlier kernel; 128: ToCsr's).
void BM_CsrPanelKernel(benchmark::State& state) {
  const int isa = static_cast<int>(state.range(0));
  if (SkipUnlessIsa(state, isa)) return;
  const CsrMatrix csr = ReservoirCsr(static_cast<int>(state.range(1)));
  const int width = 64;
  Rng rng(6, 0);
  std::vector<float> bt(static_cast<std::size_t>(csr.cols) * width), ct(1000 * width);
  for (float& v : bt) v = static_cast<float>(rng.Uniform(-1, 1));
  for (auto _ : state) {
#if defined(NICOBENCH_HAVE_V4_KERNELS)
    if (isa == 4) {
      v4::CsrPanel(csr.rows, csr.blocks(), csr.row_start.data(), csr.col.data(), csr.value.data(),
                   bt.data(), width, ct.data());
      benchmark::DoNotOptimize(ct.data());
      continue;
    }
#endif
    v3::CsrPanel(csr.rows, csr.blocks(), csr.row_start.data(), csr.col.data(), csr.value.data(),
                 bt.data(), width, ct.data());
    benchmark::DoNotOptimize(ct.data());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * csr.nonzeros() * width * state.iterations(),
                                                 benchmark::Counter::kIsRate,
                                                 benchmark::Counter::kIs1000);
}
BENCHMARK(BM_CsrPanelKernel)
    ->ArgsProduct({{3, 4}, {0, 64, 128, 256}})
    ->ArgNames({"isa", "block"})
    ->Unit(benchmark::kMicrosecond);

// The whole CsrProduct of one lockstep step (64 state columns of the reservoir's layout in,
// 64 columns out: the panel kernel plus both transposes), the active ISA; arg block as
// above. 2 x nnz x 64 flops.
void BM_CsrProduct(benchmark::State& state) {
  const CsrMatrix csr = ReservoirCsr(static_cast<int>(state.range(0)));
  const int n = 64, ldb = 1040, ldc = 1000;
  Rng rng(6, 1);
  MatrixXf b = MatrixXf::Zero(ldb, n);
  for (int j = 0; j < n; ++j) {
    for (int p = 0; p < csr.cols; ++p) b(p, j) = static_cast<float>(rng.Uniform(-1, 1));
  }
  MatrixXf c(ldc, n);
  std::vector<float> work(CsrProductWorkspace(csr, n));
  for (auto _ : state) {
    CsrProduct(csr, b.data(), ldb, c.data(), ldc, n, work.data());
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GFLOP/s"] =
      benchmark::Counter(2.0 * csr.nonzeros() * n * state.iterations(), benchmark::Counter::kIsRate,
                         benchmark::Counter::kIs1000);
}
BENCHMARK(BM_CsrProduct)->Arg(0)->Arg(128)->ArgName("block")->Unit(benchmark::kMicrosecond);

// FixedOrderProduct's dense kernel, v3 and v4 side by side, on the ESN stage's two hot
// shapes: arg shape 0 one block of the prediction sums (A [1032 x 256] stacked [x; 1; u]
// samples times their [u; y]^T [256 x 141]); 1 one lockstep step of the prediction
// readout (W_out^T [112 x 1040] times 64 state columns). 2 m k n flops.
void BM_DenseProduct(benchmark::State& state) {
  const int isa = static_cast<int>(state.range(0));
  if (SkipUnlessIsa(state, isa)) return;
  const bool block = state.range(1) == 0;
  const int m = block ? 1032 : 112, k = block ? 256 : 1040, n = block ? 141 : 64;
  Rng rng(8, 0);
  MatrixXf a(m, k), b(k, n), c(m, n);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = static_cast<float>(rng.Uniform(-1, 1));
  for (int i = 0; i < b.size(); ++i) b.data()[i] = static_cast<float>(rng.Uniform(-1, 1));
  for (auto _ : state) {
#if defined(NICOBENCH_HAVE_V4_KERNELS)
    if (isa == 4) {
      v4::DenseProduct(a.data(), m, b.data(), k, c.data(), m, m, k, n);
      benchmark::DoNotOptimize(c.data());
      continue;
    }
#endif
    v3::DenseProduct(a.data(), m, b.data(), k, c.data(), m, m, k, n);
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GFLOP/s"] =
      benchmark::Counter(2.0 * m * k * n * state.iterations(), benchmark::Counter::kIsRate,
                         benchmark::Counter::kIs1000);
}
BENCHMARK(BM_DenseProduct)
    ->ArgsProduct({{3, 4}, {0, 1}})
    ->ArgNames({"isa", "shape"})
    ->Unit(benchmark::kMicrosecond);

// The encoder's BMU lookup on the 35 x 35 x 13 A-SOM: arg 0 the scalar reference FindBmu,
// 1 FindBmuTransposed (the same neuron, 8 or 16 neurons per instruction). 3 flops per weight.
void BM_EncodeBmu(benchmark::State& state) {
  const bool transposed = state.range(0) != 0;
  const int dims = 13, neurons = 35 * 35;
  Rng rng(7, 0);
  SomCodebook som;
  som.codebook.resize(dims, neurons);
  for (int i = 0; i < som.codebook.size(); ++i) {
    som.codebook.data()[i] = static_cast<float>(rng.Normal());
  }
  const MatrixXf wt = som.codebook.transpose();
  MatrixXf z(dims, 256);
  for (int i = 0; i < z.size(); ++i) z.data()[i] = static_cast<float>(rng.Normal());
  int q = 0;
  for (auto _ : state) {
    const float* x = z.col(q++ % 256).data();
    benchmark::DoNotOptimize(transposed ? FindBmuTransposed(wt.data(), neurons, dims, x)
                                        : FindBmu(som, x));
  }
  state.counters["GFLOP/s"] =
      benchmark::Counter(3.0 * dims * neurons * state.iterations(), benchmark::Counter::kIsRate,
                         benchmark::Counter::kIs1000);
}
BENCHMARK(BM_EncodeBmu)->Arg(0)->Arg(1)->ArgName("transposed")->Unit(benchmark::kMicrosecond);

// Eq. 4: symmetrise, add lambda, LLT, solve for 27 classes.
void BM_RidgeSolve(benchmark::State& state) {
  const int units = static_cast<int>(state.range(0));
  RidgeAccumulator acc(units, kPhaseCount, true);
  Rng rng(2, 0);
  VectorXf x(units);
  for (int i = 0; i < 2 * units; ++i) {
    for (int k = 0; k < units; ++k) x[k] = static_cast<float>(rng.Normal());
    acc.Add(x.data(), i % kPhaseCount);
  }
  acc.Flush();
  for (auto _ : state) {
    RidgeAccumulator copy = acc;
    benchmark::DoNotOptimize(SolveRidge(copy, 1e-4).w_out().data());
  }
}
BENCHMARK(BM_RidgeSolve)->Arg(30)->Arg(300)->Arg(1000)->ArgName("N")->Unit(benchmark::kMillisecond);

// One reservoir step of the streaming recogniser (z-score, 2 BMU searches, Eqs. 2-3, Eq. 5),
// i.e. the latency of a frame that advances the ESN (the other 4 of 5 frames cost ~0).
void BM_StreamingLatency(benchmark::State& state) {
  const int units = static_cast<int>(state.range(0));
  Rng rng(3, 0);
  const InputEncoder encoder(RandomSom(rng, 13, 35 * 35), RandomSom(rng, 9, 18 * 18), {});
  const Reservoir r = MakeReservoir(units, encoder.dims(Context::kAll));
  MatrixXd w_out(units + 1, kPhaseCount);
  for (int i = 0; i < w_out.size(); ++i) w_out.data()[i] = rng.Normal();
  const RidgeReadout readout(units, true, w_out);
  PhaseRecognizer recognizer(r, readout, encoder, Context::kAll, /*stride=*/1);
  VectorXf arm(13), hand(9);
  for (int k = 0; k < 13; ++k) arm[k] = static_cast<float>(rng.Normal());
  for (int k = 0; k < 9; ++k) hand[k] = static_cast<float>(rng.Normal());
  const FrameContext ctx{1, 0.2f, 0.0f};
  for (auto _ : state) {
    benchmark::DoNotOptimize(recognizer.Push(arm.data(), hand.data(), ctx).phase);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_StreamingLatency)->Arg(300)->Arg(1000)->ArgName("N")->Unit(benchmark::kMicrosecond);

// A BMU walk on a width x width grid: each step moves by up to 3 cells in each direction
// (the real A-SOM BMU moves 4.9 cells a step on average), for the support decoder's chains.
std::vector<int> GridWalk(Rng& rng, int width, int steps) {
  std::vector<int> walk;
  int r = width / 2, c = width / 2;
  for (int t = 0; t < steps; ++t) {
    r = std::clamp(r + static_cast<int>(rng.UniformInt(7)) - 3, 0, width - 1);
    c = std::clamp(c + static_cast<int>(rng.UniformInt(7)) - 3, 0, width - 1);
    walk.push_back(r * width + c);
  }
  return walk;
}

// One reservoir step of the streaming recogniser and predictor: the recogniser's step, the
// prediction readout on [x(t); u(t)] (H = 5 horizons of 22 rows) and 2 x 5 nearest-neuron
// searches, with the paper's map sizes; with support 1, also the support decoder (chains of
// grid walks of 200,000 steps).
void BM_StreamingPrediction(benchmark::State& state) {
  const int units = static_cast<int>(state.range(0));
  const bool with_support = state.range(1) == 1;
  const int horizon = kDefaultHorizon;
  Rng rng(4, 0);
  const InputEncoder encoder(RandomSom(rng, 13, 35 * 35), RandomSom(rng, 9, 18 * 18), {});
  const int dims = encoder.dims(Context::kAll);
  const Reservoir r = MakeReservoir(units, dims);
  MatrixXd w_out(units + 1, kPhaseCount);
  for (int i = 0; i < w_out.size(); ++i) w_out.data()[i] = rng.Normal();
  const RidgeReadout readout(units, true, w_out);
  MatrixXd w_pred(units + dims + 1, horizon * encoder.bmu_dims());
  for (int i = 0; i < w_pred.size(); ++i) w_pred.data()[i] = 0.05 * rng.Normal();
  const PrimitivePredictor predictor(RidgeReadout(units, dims, true, w_pred), encoder.arm(),
                                     encoder.hand(), horizon);
  NeuronPhaseTable phases(35 * 35, 18 * 18);
  for (int k = 0; k < 35 * 35; ++k) phases.Add(k, k % (18 * 18), k % kPhaseCount);
  const std::vector<int> arm_walk = GridWalk(rng, 35, 200000),
                         hand_walk = GridWalk(rng, 18, 200000);
  const MarkovChain arm_chain({&arm_walk}, 35 * 35, horizon),
      hand_chain({&hand_walk}, 18 * 18, horizon);
  const TransitionSupport support{&arm_chain, &hand_chain};
  PredictingRecognizer recognizer(r, readout, predictor, phases, encoder, Context::kAll,
                                  /*stride=*/1, kDefaultWarmupSteps,
                                  with_support ? &support : nullptr);
  VectorXf arm(13), hand(9);
  for (int k = 0; k < 13; ++k) arm[k] = static_cast<float>(rng.Normal());
  for (int k = 0; k < 9; ++k) hand[k] = static_cast<float>(rng.Normal());
  const FrameContext ctx{1, 0.2f, 0.0f};
  for (auto _ : state) {
    benchmark::DoNotOptimize(recognizer.Push(arm.data(), hand.data(), ctx).arm_bmu[0]);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_StreamingPrediction)
    ->ArgsProduct({{300, 1000}, {0, 1}})
    ->ArgNames({"N", "support"})
    ->Unit(benchmark::kMicrosecond);

// The support decoder's previous form, measured beside the one-pass kernel: every neuron's
// distance stored (8 per instruction), the first minimum of all (8-lane minimum, then its
// first occurrence), then a scan of the support's index list over the stored distances.
int PreviousNearestOfAll(const float* distances, int neurons) {
  __m256 least8 = _mm256_loadu_ps(distances);
  int i = 8;
  for (; i + 8 <= neurons; i += 8) least8 = _mm256_min_ps(least8, _mm256_loadu_ps(distances + i));
  alignas(32) float lanes[8];
  _mm256_store_ps(lanes, least8);
  float least = lanes[0];
  for (float v : lanes) least = v < least ? v : least;
  for (; i < neurons; ++i) least = distances[i] < least ? distances[i] : least;
  const __m256 target = _mm256_set1_ps(least);
  int first = 0;
  for (; first + 8 <= neurons; first += 8) {
    const int mask =
        _mm256_movemask_ps(_mm256_cmp_ps(_mm256_loadu_ps(distances + first), target, _CMP_EQ_OQ));
    if (mask != 0) return first + __builtin_ctz(mask);
  }
  for (; first < neurons; ++first) {
    if (distances[first] == least) return first;
  }
  return 0;
}

void PreviousNearestAndSupport(const MatrixXf& wt, std::span<const int> among, int also,
                               const float* x, float* distances, int* nearest, int* supported) {
  const int neurons = static_cast<int>(wt.rows()), dims = static_cast<int>(wt.cols());
  for (int i = 0; i + 8 <= neurons; i += 8) {
    __m256 sum = _mm256_setzero_ps();
    for (int k = 0; k < dims; ++k) {
      const __m256 diff = _mm256_sub_ps(
          _mm256_loadu_ps(wt.data() + static_cast<long>(k) * neurons + i), _mm256_set1_ps(x[k]));
      sum = _mm256_fmadd_ps(diff, diff, sum);
    }
    _mm256_storeu_ps(distances + i, sum);
  }
  for (int i = neurons / 8 * 8; i < neurons; ++i) {
    distances[i] = SquaredDistance(wt.data() + i, neurons, dims, x);
  }
  *nearest = PreviousNearestOfAll(distances, neurons);
  int best = -1;
  float best_distance = std::numeric_limits<float>::infinity();
  auto consider = [&](int i) {
    if (best < 0 || distances[i] < best_distance || (distances[i] == best_distance && i < best)) {
      best_distance = distances[i];
      best = i;
    }
  };
  for (int i : among) consider(i);
  consider(also);
  *supported = best;
}

// A trained map's shape: a smooth sheet through the d-dimensional space over a width x width
// grid (each feature a sum of slow waves along the rows and the columns), identity z-scoring.
SomCodebook SheetSom(Rng& rng, int d, int width) {
  SomCodebook s;
  s.codebook.resize(d, width * width);
  for (int k = 0; k < d; ++k) {
    const double a = rng.Uniform(0.5, 2.0), b = rng.Uniform(0.5, 2.0);
    const double phase_a = rng.Uniform(0.0, 6.28), phase_b = rng.Uniform(0.0, 6.28);
    for (int r = 0; r < width; ++r) {
      for (int c = 0; c < width; ++c) {
        s.codebook(k, r * width + c) =
            static_cast<float>(std::sin(3.14159 * a * r / width + phase_a) +
                               std::cos(3.14159 * b * c / width + phase_b) + 0.05 * rng.Normal());
      }
    }
  }
  s.mean = VectorXf::Zero(d);
  s.stddev = VectorXf::Ones(d);
  return s;
}

// The test pass's decoding of one output column: both maps at h = 1..5 (the paper's map
// sizes, smooth sheets as codebooks; chains of 200,000-step grid walks, the column's current
// BMUs and predicted vectors following the walks), both decoders. arg form = 2:
// PrimitivePredictor::NearestAndSupportBmusOfColumn (DecodeOutputColumn's: all five horizons
// in one pass over each codebook, the previous column's neurons as hints); 1:
// NearestAndSupportBmus per horizon (one pass per horizon that keeps both minima, the support a
// bit mask, the previous horizon's neurons as hints); 0: the form before both, above. All
// three give the same neurons (checked before timing).
void BM_SupportDecoding(benchmark::State& state) {
  const int form = static_cast<int>(state.range(0));
  const int horizon = kDefaultHorizon;
  Rng rng(6, 0);
  const SomCodebook arm = SheetSom(rng, 13, 35), hand = SheetSom(rng, 9, 18);
  const int dims = 22;
  const PrimitivePredictor predictor(RidgeReadout(1, false, MatrixXd::Zero(1, horizon * dims)), arm,
                                     hand, horizon);
  const std::vector<int> arm_walk = GridWalk(rng, 35, 200000),
                         hand_walk = GridWalk(rng, 18, 200000);
  const MarkovChain arm_chain({&arm_walk}, 35 * 35, horizon),
      hand_chain({&hand_walk}, 18 * 18, horizon);
  const TransitionSupport support{&arm_chain, &hand_chain};
  const MatrixXf arm_t = arm.codebook.transpose(), hand_t = hand.codebook.transpose();
  // Each block near the neuron the walk reaches h steps on (0.18 z-units RMS away, what the
  // real readout's vectors are from the neurons they snap to).
  constexpr int kColumns = 256;
  MatrixXf columns(horizon * dims, kColumns);
  for (int c = 0; c < kColumns; ++c) {
    for (int h = 1; h <= horizon; ++h) {
      float* block = columns.col(c).data() + (h - 1) * dims;
      for (int k = 0; k < arm.dims(); ++k) {
        block[k] = arm.codebook(k, arm_walk[c + h]) + static_cast<float>(0.18 * rng.Normal());
      }
      for (int k = 0; k < hand.dims(); ++k) {
        block[arm.dims() + k] =
            hand.codebook(k, hand_walk[c + h]) + static_cast<float>(0.18 * rng.Normal());
      }
    }
  }
  std::vector<float> distances(arm.neurons());
  std::vector<int> arm_out(horizon), hand_out(horizon), support_arm_out(horizon),
      support_hand_out(horizon);
  std::vector<DecodeHints> hints(horizon);
  auto decode = [&](int c, int* out) {
    const int arm_now = arm_walk[c], hand_now = hand_walk[c];
    if (form == 2) {  // as DecodeOutputColumn: the previous column's neurons as hints
      for (int h = 1; h <= horizon; ++h) {
        const int k = 4 * (h < horizon ? h : h - 1);
        hints[h - 1] = DecodeHints{out[k], out[k + 1], out[k + 2], out[k + 3]};
      }
      predictor.NearestAndSupportBmusOfColumn(
          columns.col(c).data(), horizon, arm_now, hand_now, support, arm_out.data(),
          hand_out.data(), support_arm_out.data(), support_hand_out.data(), hints.data());
      for (int h = 0; h < horizon; ++h) {
        out[4 * h] = arm_out[h];
        out[4 * h + 1] = hand_out[h];
        out[4 * h + 2] = support_arm_out[h];
        out[4 * h + 3] = support_hand_out[h];
      }
      return;
    }
    for (int h = 1; h <= horizon; ++h) {
      const float* block = columns.col(c).data() + (h - 1) * dims;
      int* o = out + 4 * (h - 1);
      if (form == 1) {  // the previous horizon's neurons as hints
        const DecodeHints hints = h == 1 ? DecodeHints{} : DecodeHints{o[-4], o[-3], o[-2], o[-1]};
        predictor.NearestAndSupportBmus(block, h, arm_now, hand_now, support, o, o + 1, o + 2,
                                        o + 3, hints);
        continue;
      }
      PreviousNearestAndSupport(arm_t, arm_chain.Reachable(arm_now, h), arm_now, block,
                                distances.data(), o, o + 2);
      PreviousNearestAndSupport(hand_t, hand_chain.Reachable(hand_now, h), hand_now,
                                block + arm.dims(), distances.data(), o + 1, o + 3);
    }
  };
  std::vector<int> out(4 * horizon), reference(4 * horizon);
  for (int c = 0; c < kColumns; ++c) {  // both forms decode the same neurons
    decode(c, out.data());
    for (int h = 1; h <= horizon; ++h) {
      int* r = reference.data() + 4 * (h - 1);
      predictor.NearestAndSupportBmus(columns.col(c).data() + (h - 1) * dims, h, arm_walk[c],
                                      hand_walk[c], support, r, r + 1, r + 2, r + 3);
    }
    if (out != reference) state.SkipWithError("the two decoders disagree");
  }
  int c = 0;
  for (auto _ : state) {
    decode(c, out.data());
    benchmark::DoNotOptimize(out.data());
    c = (c + 1) % kColumns;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(IsaName(ActiveIsa()));
}
BENCHMARK(BM_SupportDecoding)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("form")
    ->Unit(benchmark::kMicrosecond);

// The readout product of a lockstep batch of 8 columns at N = 1,000 ([x; u] of 31 inputs,
// H = 5 horizons of 22 rows): arg rows = 0, every horizon (Outputs, 112 rows, what the
// imagination computed); 1, the h = 1 block alone (NextOutputs, 24 rows, what it needs).
void BM_PredictionReadoutRows(benchmark::State& state) {
  const bool next_only = state.range(0) == 1;
  const int units = 1000, horizon = kDefaultHorizon;
  Rng rng(7, 0);
  const InputEncoder encoder(RandomSom(rng, 13, 35 * 35), RandomSom(rng, 9, 18 * 18), {});
  const int dims = encoder.dims(Context::kAll);
  const Reservoir r = MakeReservoir(units, dims);
  MatrixXd w_pred(units + dims + 1, horizon * encoder.bmu_dims());
  for (int i = 0; i < w_pred.size(); ++i) w_pred.data()[i] = 0.05 * rng.Normal();
  const PrimitivePredictor predictor(RidgeReadout(units, dims, true, w_pred), encoder.arm(),
                                     encoder.hand(), horizon);
  constexpr int kBatch = 8;
  MatrixXf z(r.column_stride(), kBatch);
  for (int i = 0; i < z.size(); ++i) z.data()[i] = static_cast<float>(rng.Uniform(-1, 1));
  MatrixXf out(predictor.output_rows(), kBatch);
  for (auto _ : state) {
    if (next_only) {
      predictor.NextOutputs(z.data(), r.column_stride(), kBatch, out.data());
    } else {
      predictor.Outputs(z.data(), r.column_stride(), kBatch, out.data());
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
  state.SetLabel(IsaName(ActiveIsa()));
}
BENCHMARK(BM_PredictionReadoutRows)->Arg(0)->Arg(1)->ArgName("rows")->Unit(benchmark::kMicrosecond);

}  // namespace
