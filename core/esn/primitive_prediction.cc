#include "core/esn/primitive_prediction.h"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/common/check.h"
#include "core/common/isa.h"
#include "core/esn/prediction_statistics.h"
#include "core/esn/simd_kernels.h"
#include "core/esn/squared_distance.h"

namespace nicobench::esn {
namespace {

// Every neuron's squared distance to x on the transposed codebook wt [neurons x dims], 8
// neurons per instruction: per lane FindBmu's chain (one FMA per feature, in feature order,
// from +0), so each distance has FindBmu's bits.
void SquaredDistances(const float* wt, int neurons, int dims, const float* x, float* out) {
  int i = 0;
#if defined(__AVX2__) && defined(__FMA__)
  for (; i + 8 <= neurons; i += 8) {
    __m256 sum = _mm256_setzero_ps();
    for (int k = 0; k < dims; ++k) {
      const __m256 diff = _mm256_sub_ps(_mm256_loadu_ps(wt + static_cast<long>(k) * neurons + i),
                                        _mm256_set1_ps(x[k]));
      sum = _mm256_fmadd_ps(diff, diff, sum);
    }
    _mm256_storeu_ps(out + i, sum);
  }
#endif
  for (; i < neurons; ++i) out[i] = SquaredDistance(wt + i, neurons, dims, x);
}

// FindBmuAmong on precomputed distances: the same minimum and tie rule.
int NearestAmong(const float* distances, std::span<const int> among, int also) {
  int best = -1;
  float best_distance = std::numeric_limits<float>::infinity();
  auto consider = [&](int i) {
    if (best < 0 || distances[i] < best_distance || (distances[i] == best_distance && i < best)) {
      best_distance = distances[i];
      best = i;
    }
  };
  for (int i : among) consider(i);
  if (also >= 0) consider(also);
  return best;
}

// FindBmu on precomputed distances: the first minimum.
int NearestOfAll(const float* distances, int neurons) {
  int best = 0;
  for (int i = 1; i < neurons; ++i) {
    if (distances[i] < distances[best]) best = i;
  }
  return best;
}

// The dispatched one-pass kernel (simd_kernels.h); false where it does not decide.
bool NearestAndMasked(const float* wt, int neurons, int dims, const float* x,
                      std::span<const std::uint64_t> mask, int guess, int masked_guess,
                      int* nearest, int* masked) {
  NB_DEMAND(static_cast<int>(mask.size()) * 64 >= neurons && guess >= 0 && guess < neurons &&
            masked_guess >= 0 && masked_guess < neurons);
#if defined(NICOBENCH_HAVE_V4_KERNELS)
  if (ActiveIsa() == Isa::kV4) {
    return v4::NearestAndMaskedNearest(wt, neurons, dims, x, mask.data(), guess, masked_guess,
                                       nearest, masked);
  }
#endif
#if defined(__AVX2__) && defined(__FMA__)
  return v3::NearestAndMaskedNearest(wt, neurons, dims, x, mask.data(), guess, masked_guess,
                                     nearest, masked);
#else
  return false;
#endif
}

// The kernels' guess of the support's minimum: `support_hint` if in the support, else `also`
// (the current BMU, always in it).
int MaskedGuess(std::span<const std::uint64_t> mask, int support_hint, int also) {
  const bool hint_in_support =
      support_hint >= 0 && ((mask[support_hint / 64] >> (support_hint % 64)) & 1u) != 0;
  return hint_in_support ? support_hint : also;
}

// Where the kernels do not decide (no finite minimum): the scalar scans of every distance.
void ScanNearestAndSupport(const SomCodebook& som, const MatrixXf& som_t,
                           std::span<const int> among, int also, const float* x, int* nearest,
                           int* supported) {
  thread_local std::vector<float> distances;  // grows once per thread
  if (distances.size() < static_cast<std::size_t>(som.neurons())) distances.resize(som.neurons());
  SquaredDistances(som_t.data(), som.neurons(), som.dims(), x, distances.data());
  *nearest = NearestOfAll(distances.data(), som.neurons());
  *supported = NearestAmong(distances.data(), among, also);
}

// The nearest neuron of all and of the chain's support (`among` plus `also`, as the bit mask
// `mask`) of one map: one vectorised pass that keeps both minima and abandons the neurons
// that can win neither, bounded from the start by `hint` (any neuron, -1: none) and
// `support_hint` (used if in the support, else `also`, the current BMU); where it does not
// decide (no finite minimum), the scalar scans of every distance.
void NearestAndSupportBmu(const SomCodebook& som, const MatrixXf& som_t, std::span<const int> among,
                          int also, std::span<const std::uint64_t> mask, const float* x, int hint,
                          int support_hint, int* nearest, int* supported) {
  const int masked_guess = MaskedGuess(mask, support_hint, also);
  if (!NearestAndMasked(som_t.data(), som.neurons(), som.dims(), x, mask,
                        hint >= 0 ? hint : masked_guess, masked_guess, nearest, supported)) {
    ScanNearestAndSupport(som, som_t, among, also, x, nearest, supported);
  }
}

// The dispatched many-query kernel (simd_kernels.h); decided[q] false where it does not
// decide query q.
void NearestAndMaskedMany(const float* wt, int neurons, int dims, const float* x, int x_stride,
                          int queries, const std::uint64_t* const* masks, const int* guesses,
                          const int* masked_guesses, int* nearest, int* masked, bool* decided) {
#if defined(NICOBENCH_HAVE_V4_KERNELS)
  if (ActiveIsa() == Isa::kV4) {
    return v4::NearestAndMaskedNearestMany(wt, neurons, dims, x, x_stride, queries, masks, guesses,
                                           masked_guesses, nearest, masked, decided);
  }
#endif
#if defined(__AVX2__) && defined(__FMA__)
  v3::NearestAndMaskedNearestMany(wt, neurons, dims, x, x_stride, queries, masks, guesses,
                                  masked_guesses, nearest, masked, decided);
#else
  std::fill_n(decided, queries, false);
#endif
}

// NearestBmus of `count` blocks on one map: the many-query kernel where it decides, else
// FindBmuTransposed (FindBmu's neuron also for non-finite distances).
void NearestOfBlocks(const SomCodebook& som, const MatrixXf& som_t, const float* x, int x_stride,
                     int count, const int* guesses, int* nearest) {
  constexpr int kAtOnce = 64;
  bool decided[kAtOnce];
  for (int q0 = 0; q0 < count; q0 += kAtOnce) {
    const int n = std::min(kAtOnce, count - q0);
    const float* xq = x + static_cast<long>(q0) * x_stride;
#if defined(NICOBENCH_HAVE_V4_KERNELS)
    if (ActiveIsa() == Isa::kV4) {
      v4::NearestNeuronsMany(som_t.data(), som.neurons(), som.dims(), xq, x_stride, n, guesses + q0,
                             nearest + q0, decided);
    } else
#endif
    {
#if defined(__AVX2__) && defined(__FMA__)
      v3::NearestNeuronsMany(som_t.data(), som.neurons(), som.dims(), xq, x_stride, n, guesses + q0,
                             nearest + q0, decided);
#else
      std::fill_n(decided, n, false);
#endif
    }
    for (int q = 0; q < n; ++q) {
      if (decided[q]) continue;
      nearest[q0 + q] = FindBmuTransposed(som_t.data(), som.neurons(), som.dims(),
                                          xq + static_cast<long>(q) * x_stride);
    }
  }
}

// At most this many horizons of a column go through the codebooks together.
constexpr int kHorizonsAtOnce = 8;

// NearestAndSupportBmu of horizons h0 + 1 .. h0 + count of one map for one column at once:
// query q is the block of horizon h0 + q + 1 at x + q * x_stride, its support
// chain.SupportMask(now, h0 + q + 1), its hints hint[q] and support_hint[q].
void NearestAndSupportBmuOfHorizons(const SomCodebook& som, const MatrixXf& som_t,
                                    const MarkovChain& chain, int now, int h0, int count,
                                    const float* x, int x_stride, const int* hint,
                                    const int* support_hint, int* nearest, int* supported) {
  NB_DEMAND(count >= 1 && count <= kHorizonsAtOnce);
  const std::uint64_t* masks[kHorizonsAtOnce];
  int guesses[kHorizonsAtOnce], masked_guesses[kHorizonsAtOnce];
  bool decided[kHorizonsAtOnce];
  for (int q = 0; q < count; ++q) {
    const std::span<const std::uint64_t> mask = chain.SupportMask(now, h0 + q + 1);
    NB_DEMAND(static_cast<int>(mask.size()) * 64 >= som.neurons());
    NB_DEMAND(hint[q] < som.neurons() && support_hint[q] < som.neurons());
    masks[q] = mask.data();
    masked_guesses[q] = MaskedGuess(mask, support_hint[q], now);
    guesses[q] = hint[q] >= 0 ? hint[q] : masked_guesses[q];
  }
  NearestAndMaskedMany(som_t.data(), som.neurons(), som.dims(), x, x_stride, count, masks, guesses,
                       masked_guesses, nearest, supported, decided);
  for (int q = 0; q < count; ++q) {
    if (decided[q]) continue;
    ScanNearestAndSupport(som, som_t, chain.Reachable(now, h0 + q + 1), now,
                          x + static_cast<long>(q) * x_stride, &nearest[q], &supported[q]);
  }
}

// The support decoder of one map: a small support is searched neuron by neuron, a large one
// through all distances at once (NearestAndSupportBmu); both give FindBmuAmong's neuron.
int SupportBmu(const SomCodebook& som, const MatrixXf& som_t, std::span<const int> among, int also,
               std::span<const std::uint64_t> mask, const float* x) {
  if (among.size() * 4 < static_cast<std::size_t>(som.neurons())) {
    return FindBmuAmong(som, among, also, x);
  }
  int nearest = 0, supported = 0;
  NearestAndSupportBmu(som, som_t, among, also, mask, x, -1, -1, &nearest, &supported);
  return supported;
}

double GridDistance(int a, int b, int width) {
  const double dr = a / width - b / width;
  const double dc = a % width - b % width;
  return std::sqrt(dr * dr + dc * dc);
}

// Sums of one method's scores per horizon; merged in trial order.
struct HorizonSums {
  std::int64_t samples = 0, arm_hits = 0, hand_hits = 0, both_hits = 0, phase_hits = 0;
  double arm_distance = 0.0, hand_distance = 0.0, squared_error = 0.0;
  std::int64_t arm_changes = 0, hand_changes = 0, arm_change_hits = 0, hand_change_hits = 0;
  std::int64_t arm_stays = 0, hand_stays = 0;
  double snap_error = 0.0;

  void Add(const HorizonSums& o) {
    arm_changes += o.arm_changes;
    hand_changes += o.hand_changes;
    arm_change_hits += o.arm_change_hits;
    hand_change_hits += o.hand_change_hits;
    arm_stays += o.arm_stays;
    hand_stays += o.hand_stays;
    snap_error += o.snap_error;
    samples += o.samples;
    arm_hits += o.arm_hits;
    hand_hits += o.hand_hits;
    both_hits += o.both_hits;
    phase_hits += o.phase_hits;
    arm_distance += o.arm_distance;
    hand_distance += o.hand_distance;
    squared_error += o.squared_error;
  }
};

HorizonMetrics Finish(const HorizonSums& s, int horizon, int dims) {
  HorizonMetrics m;
  m.horizon = horizon;
  m.samples = s.samples;
  if (s.samples == 0) return m;
  const double n = static_cast<double>(s.samples);
  m.arm_top1 = s.arm_hits / n;
  m.hand_top1 = s.hand_hits / n;
  m.both_top1 = s.both_hits / n;
  m.arm_grid_distance = s.arm_distance / n;
  m.hand_grid_distance = s.hand_distance / n;
  m.rmse = std::sqrt(s.squared_error / (n * dims));
  m.phase_accuracy = s.phase_hits / n;
  m.arm_change_fraction = s.arm_changes / n;
  m.hand_change_fraction = s.hand_changes / n;
  if (s.arm_changes > 0) m.arm_change_top1 = static_cast<double>(s.arm_change_hits) / s.arm_changes;
  if (s.hand_changes > 0) {
    m.hand_change_top1 = static_cast<double>(s.hand_change_hits) / s.hand_changes;
  }
  m.arm_predicted_stay = s.arm_stays / n;
  m.hand_predicted_stay = s.hand_stays / n;
  m.snap_rmse = std::sqrt(s.snap_error / (n * dims));
  return m;
}

// The squared error of a predicted vector (arm part then hand part) against the true BMUs.
double SquaredError(const float* predicted, const SomCodebook& arm, const SomCodebook& hand,
                    int arm_true, int hand_true) {
  double sum = 0.0;
  for (int i = 0; i < arm.dims(); ++i) {
    const double e = predicted[i] - arm.codebook(i, arm_true);
    sum += e * e;
  }
  for (int i = 0; i < hand.dims(); ++i) {
    const double e = predicted[arm.dims() + i] - hand.codebook(i, hand_true);
    sum += e * e;
  }
  return sum;
}

// The checks of a test pass of the predictor over `sequences`.
void ValidatePredictionPass(const Reservoir& reservoir, const PrimitivePredictor& predictor,
                            std::span<const SequenceRef> sequences) {
  NB_THROW_UNLESS(predictor.readout().units() == reservoir.units(),
                  "prediction: readout has " << predictor.readout().units()
                                             << " units, reservoir " << reservoir.units());
  NB_THROW_UNLESS(predictor.readout().inputs() == 0 ||
                      predictor.readout().inputs() == reservoir.input_dims(),
                  "prediction: readout reads " << predictor.readout().inputs()
                                               << " inputs, reservoir has "
                                               << reservoir.input_dims());
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    NB_THROW_UNLESS(
        sequences[i].Fits(reservoir.input_dims()),
        "prediction: sequence " << i << ": inputs: expected " << reservoir.input_dims() << " rows");
  }
}

// The test pass of the predictor (and, with `phase_readout`, Eq. 5 into `phases`): calls
// on_column(t, sequence, column) for every post-warm-up step of every sequence with its
// output column [output_rows()], from the group's thread. @pre ValidatePredictionPass.
template <typename OnColumn>
void RunPredictionPass(const Reservoir& reservoir, const PrimitivePredictor& predictor,
                       std::span<const SequenceRef> sequences, const LockstepOptions& options,
                       const Parallelism& parallelism, const RidgeReadout* phase_readout,
                       std::vector<std::vector<int>>* phases, std::span<const int> which,
                       const OnColumn& on_column) {
  for (int g : which) NB_DEMAND(0 <= g && g < kLockstepGroups);
  NB_DEMAND((phase_readout == nullptr) == (phases == nullptr));
  const int warmup = options.warmup_steps;
  if (phases != nullptr) {
    phases->assign(sequences.size(), {});
    for (std::size_t i = 0; i < sequences.size(); ++i) {
      (*phases)[i].assign(std::max(0, sequences[i].steps() - warmup), -1);
    }
  }
  const std::vector<std::vector<int>> groups = LockstepGroups(sequences, options.batch_size);
  const int stride = reservoir.column_stride();
  const int rows = predictor.output_rows();
  const int count = static_cast<int>(which.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(parallelism.num_threads())
  for (int k = 0; k < count; ++k) {
    MatrixXf out(rows, options.batch_size);
    MatrixXf scores(phase_readout != nullptr ? phase_readout->padded_classes() : 1,
                    options.batch_size);
    std::vector<int> labels(options.batch_size);
    RunLockstep(reservoir, sequences, groups[which[k]], options.batch_size,
                [&](int t, int active, const float* z, const int* seq) {
                  if (t < warmup) return;
                  predictor.Outputs(z, stride, active, out.data());
                  for (int j = 0; j < active; ++j) on_column(t, seq[j], out.col(j).data());
                  if (phase_readout == nullptr) return;
                  phase_readout->Predict(z, stride, active, scores.data(), labels.data());
                  for (int j = 0; j < active; ++j) (*phases)[seq[j]][t - warmup] = labels[j];
                });
  }
}

}  // namespace

RidgeAccumulator CollectPredictionStatistics(const Reservoir& reservoir,
                                             std::span<const SequenceRef> sequences,
                                             int target_dims, int horizon, bool bias,
                                             const LockstepOptions& options,
                                             const Parallelism& parallelism, bool readout_input,
                                             RidgeAccumulator* phase_statistics) {
  const PredictionTargets targets{target_dims, horizon, readout_input};
  if (phase_statistics != nullptr) {
    NB_DEMAND(phase_statistics->units() == reservoir.units() && phase_statistics->samples() == 0);
    LockstepOptions shared = options;
    shared.xtx_precision = phase_statistics->precision();
    TrainingStatistics stats =
        CollectTrainingStatistics(reservoir, sequences, phase_statistics->classes(),
                                  phase_statistics->bias(), targets, shared, parallelism);
    NB_DEMAND(stats.phase.bias() == bias);
    phase_statistics->Merge(stats.phase);
    return stats.PredictionEquations();
  }
  // The shared X^T X still needs a recognition-shaped accumulator: one class, labels 0.
  std::vector<std::vector<int>> zeros(sequences.size());
  std::vector<SequenceRef> unlabelled(sequences.begin(), sequences.end());
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    NB_THROW_UNLESS(sequences[i].inputs != nullptr || sequences[i].columns != nullptr,
                    "prediction: sequence " << i << ": expected inputs");
    zeros[i].assign(sequences[i].steps(), 0);
    unlabelled[i].labels = &zeros[i];
  }
  TrainingStatistics stats =
      CollectTrainingStatistics(reservoir, unlabelled, 1, bias, targets, options, parallelism);
  return stats.PredictionEquations();
}

PrimitivePredictor::PrimitivePredictor(RidgeReadout readout, const SomCodebook& arm,
                                       const SomCodebook& hand, int horizon)
    : readout_(std::move(readout)),
      arm_(&arm),
      hand_(&hand),
      arm_t_(arm.codebook.transpose()),
      hand_t_(hand.codebook.transpose()),
      horizon_(horizon) {
  NB_THROW_UNLESS(horizon >= 1, "prediction.horizon: expected >= 1, got " << horizon);
  NB_THROW_UNLESS(readout_.classes() == horizon * target_dims(),
                  "prediction: readout: expected " << horizon * target_dims() << " outputs, got "
                                                   << readout_.classes());
}

void PrimitivePredictor::Outputs(const float* z, int ldz, int n, float* out) const {
  readout_.Outputs(z, ldz, n, out);
}

void PrimitivePredictor::NextOutputs(const float* z, int ldz, int n, float* out) const {
  readout_.LeadingOutputs(z, ldz, n, next_rows(), out);
}

void PrimitivePredictor::NearestBmus(const float* block, int* arm_bmu, int* hand_bmu, int arm_guess,
                                     int hand_guess) const {
  *arm_bmu = FindBmuTransposed(arm_t_.data(), arm_->neurons(), arm_->dims(), block, arm_guess);
  *hand_bmu = FindBmuTransposed(hand_t_.data(), hand_->neurons(), hand_->dims(),
                                block + arm_->dims(), hand_guess);
}

void PrimitivePredictor::NearestAndSupportBmus(const float* block, int h, int arm_now, int hand_now,
                                               const TransitionSupport& support, int* arm_bmu,
                                               int* hand_bmu, int* support_arm_bmu,
                                               int* support_hand_bmu,
                                               const DecodeHints& hints) const {
  NB_DEMAND(support.arm != nullptr && support.hand != nullptr);
  NB_DEMAND(support.arm->states() == arm_->neurons() && support.hand->states() == hand_->neurons());
  NB_DEMAND(hints.arm < arm_->neurons() && hints.support_arm < arm_->neurons() &&
            hints.hand < hand_->neurons() && hints.support_hand < hand_->neurons());
  NearestAndSupportBmu(*arm_, arm_t_, support.arm->Reachable(arm_now, h), arm_now,
                       support.arm->SupportMask(arm_now, h), block, hints.arm, hints.support_arm,
                       arm_bmu, support_arm_bmu);
  NearestAndSupportBmu(*hand_, hand_t_, support.hand->Reachable(hand_now, h), hand_now,
                       support.hand->SupportMask(hand_now, h), block + arm_->dims(), hints.hand,
                       hints.support_hand, hand_bmu, support_hand_bmu);
}

void PrimitivePredictor::NearestBmusOfBlocks(const float* blocks, int ld, int count,
                                             const int* arm_guess, const int* hand_guess,
                                             int* arm_bmu, int* hand_bmu) const {
  NB_DEMAND(count >= 0 && ld >= target_dims());
  for (int q = 0; q < count; ++q) {
    NB_DEMAND(arm_guess[q] >= 0 && arm_guess[q] < arm_->neurons() && hand_guess[q] >= 0 &&
              hand_guess[q] < hand_->neurons());
  }
  NearestOfBlocks(*arm_, arm_t_, blocks, ld, count, arm_guess, arm_bmu);
  NearestOfBlocks(*hand_, hand_t_, blocks + arm_->dims(), ld, count, hand_guess, hand_bmu);
}

void PrimitivePredictor::NearestAndSupportBmusOfColumn(const float* column, int horizons,
                                                       int arm_now, int hand_now,
                                                       const TransitionSupport& support,
                                                       int* arm_bmu, int* hand_bmu,
                                                       int* support_arm_bmu, int* support_hand_bmu,
                                                       const DecodeHints* hints) const {
  NB_DEMAND(support.arm != nullptr && support.hand != nullptr);
  NB_DEMAND(support.arm->states() == arm_->neurons() && support.hand->states() == hand_->neurons());
  NB_DEMAND(horizons >= 1 && horizons <= horizon_);
  const int stride = target_dims();
  for (int h0 = 0; h0 < horizons; h0 += kHorizonsAtOnce) {
    const int count = std::min(kHorizonsAtOnce, horizons - h0);
    int arm_hint[kHorizonsAtOnce], hand_hint[kHorizonsAtOnce], support_arm_hint[kHorizonsAtOnce],
        support_hand_hint[kHorizonsAtOnce];
    for (int q = 0; q < count; ++q) {
      const DecodeHints hq = hints != nullptr ? hints[h0 + q] : DecodeHints{};
      arm_hint[q] = hq.arm;
      hand_hint[q] = hq.hand;
      support_arm_hint[q] = hq.support_arm;
      support_hand_hint[q] = hq.support_hand;
    }
    const float* block = column + static_cast<long>(h0) * stride;
    NearestAndSupportBmuOfHorizons(*arm_, arm_t_, *support.arm, arm_now, h0, count, block, stride,
                                   arm_hint, support_arm_hint, arm_bmu + h0, support_arm_bmu + h0);
    NearestAndSupportBmuOfHorizons(*hand_, hand_t_, *support.hand, hand_now, h0, count,
                                   block + arm_->dims(), stride, hand_hint, support_hand_hint,
                                   hand_bmu + h0, support_hand_bmu + h0);
  }
}

void PrimitivePredictor::SupportBmus(const float* block, int h, int arm_now, int hand_now,
                                     const TransitionSupport& support, int* arm_bmu,
                                     int* hand_bmu) const {
  NB_DEMAND(support.arm != nullptr && support.hand != nullptr);
  NB_DEMAND(support.arm->states() == arm_->neurons() && support.hand->states() == hand_->neurons());
  *arm_bmu = SupportBmu(*arm_, arm_t_, support.arm->Reachable(arm_now, h), arm_now,
                        support.arm->SupportMask(arm_now, h), block);
  *hand_bmu = SupportBmu(*hand_, hand_t_, support.hand->Reachable(hand_now, h), hand_now,
                         support.hand->SupportMask(hand_now, h), block + arm_->dims());
}

std::vector<MatrixXf> PredictPrimitivesLockstep(
    const Reservoir& reservoir, const PrimitivePredictor& predictor,
    std::span<const SequenceRef> sequences, const LockstepOptions& options,
    const Parallelism& parallelism, const RidgeReadout* phase_readout,
    std::vector<std::vector<int>>* phases) {
  ValidatePredictionPass(reservoir, predictor, sequences);
  const int warmup = options.warmup_steps;
  std::vector<MatrixXf> result(sequences.size());
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    result[i].resize(predictor.output_rows(), std::max(0, sequences[i].steps() - warmup));
  }
  RunPredictionPass(reservoir, predictor, sequences, options, parallelism, phase_readout, phases,
                    AllLockstepGroups(), [&](int t, int sequence, const float* column) {
                      std::copy_n(column, predictor.output_rows(),
                                  result[sequence].col(t - warmup).data());
                    });
  return result;
}

NeuronPhaseTable::NeuronPhaseTable(int arm_neurons, int hand_neurons, int phases)
    : arm_(MatrixXd::Zero(arm_neurons, phases)),
      hand_(MatrixXd::Zero(hand_neurons, phases)),
      arm_share_(MatrixXd::Zero(phases, arm_neurons)),
      hand_share_(MatrixXd::Zero(phases, hand_neurons)),
      arm_won_(arm_neurons, 0),
      hand_won_(hand_neurons, 0) {}

void NeuronPhaseTable::Add(int arm_bmu, int hand_bmu, int phase) {
  NB_DEMAND(phase >= 0 && phase < arm_.cols());
  arm_(arm_bmu, phase) += 1.0;
  hand_(hand_bmu, phase) += 1.0;
  arm_won_[arm_bmu] = 1;
  hand_won_[hand_bmu] = 1;
  // The two neurons' shares, kept current (Dominant runs for every scored step and horizon).
  const double a = arm_.row(arm_bmu).sum(), h = hand_.row(hand_bmu).sum();
  for (int k = 0; k < arm_.cols(); ++k) {
    arm_share_(k, arm_bmu) = arm_(arm_bmu, k) / a;
    hand_share_(k, hand_bmu) = hand_(hand_bmu, k) / h;
  }
}

int NeuronPhaseTable::Dominant(int arm_bmu, int hand_bmu) const {
  // A neuron that never won has all shares 0.
  const double* a = arm_share_.col(arm_bmu).data();
  const double* h = hand_share_.col(hand_bmu).data();
  if (!arm_won_[arm_bmu] && !hand_won_[hand_bmu]) return -1;
  int best = 0;
  double best_score = -1.0;
  for (int k = 0; k < arm_.cols(); ++k) {
    const double score = a[k] + h[k];
    if (score > best_score) {
      best_score = score;
      best = k;
    }
  }
  return best;
}

MarkovChain::MarkovChain(const std::vector<const std::vector<int>*>& sequences, int states,
                         int max_horizon)
    : states_(states), max_horizon_(max_horizon) {
  NB_THROW_UNLESS(states >= 1 && max_horizon >= 1,
                  "markov chain: expected >= 1 states and horizon, got " << states << ", "
                                                                          << max_horizon);
  // Sparse rows of transition counts: successors of each state.
  std::vector<std::map<int, double>> counts(states);
  for (const std::vector<int>* seq : sequences) {
    for (std::size_t t = 0; t < seq->size(); ++t) {
      const int s = (*seq)[t];
      NB_THROW_UNLESS(s >= 0 && s < states,
                      "markov chain: state: expected 0.." << states - 1 << ", got " << s);
      if (t == 0) continue;
      counts[(*seq)[t - 1]][s] += 1.0;
      ++transitions_;
    }
  }
  std::vector<std::vector<std::pair<int, double>>> rows(states);
  for (int s = 0; s < states; ++s) {
    double total = 0.0;
    for (const auto& [to, c] : counts[s]) total += c;
    if (total == 0.0) {
      rows[s].push_back({s, 1.0});
      continue;
    }
    for (const auto& [to, c] : counts[s]) rows[s].push_back({to, c / total});
  }
  // e_s T^h for every s by sparse propagation of the distribution (states with mass only).
  // Its support is exact: a reached state's mass is a product of at most H positive
  // probabilities >= 1 / transitions, far above double's underflow.
  table_.assign(static_cast<std::size_t>(states) * max_horizon, 0);
  reachable_offsets_.assign(1, 0);
  support_masks_.assign(static_cast<std::size_t>(states) * max_horizon * mask_words(), 0);
  VectorXd p(states), next(states);
  for (int s = 0; s < states; ++s) {
    p.setZero();
    p[s] = 1.0;
    for (int h = 1; h <= max_horizon; ++h) {
      next.setZero();
      for (int from = 0; from < states; ++from) {
        if (p[from] == 0.0) continue;
        for (const auto& [to, q] : rows[from]) next[to] += p[from] * q;
      }
      p.swap(next);
      Eigen::Index best = 0;
      p.maxCoeff(&best);  // first maximum: ties to the lowest index
      table_[static_cast<std::size_t>(s) * max_horizon + h - 1] = static_cast<int>(best);
      std::uint64_t* mask = support_masks_.data() +
                            (static_cast<std::size_t>(s) * max_horizon + h - 1) * mask_words();
      mask[s / 64] |= std::uint64_t{1} << (s % 64);
      for (int to = 0; to < states; ++to) {
        if (p[to] > 0.0) {
          reachable_.push_back(to);
          mask[to / 64] |= std::uint64_t{1} << (to % 64);
        }
      }
      reachable_offsets_.push_back(reachable_.size());
    }
  }
}

int MarkovChain::Predict(int state, int h) const {
  NB_DEMAND(state >= 0 && state < states_ && h >= 1 && h <= max_horizon_);
  return table_[static_cast<std::size_t>(state) * max_horizon_ + h - 1];
}

std::span<const int> MarkovChain::Reachable(int state, int h) const {
  NB_DEMAND(state >= 0 && state < states_ && h >= 1 && h <= max_horizon_);
  const std::size_t k = static_cast<std::size_t>(state) * max_horizon_ + h - 1;
  return {reachable_.data() + reachable_offsets_[k],
          reachable_offsets_[k + 1] - reachable_offsets_[k]};
}

std::span<const std::uint64_t> MarkovChain::SupportMask(int state, int h) const {
  NB_DEMAND(state >= 0 && state < states_ && h >= 1 && h <= max_horizon_);
  const std::size_t words = static_cast<std::size_t>(mask_words());
  return {support_masks_.data() + (static_cast<std::size_t>(state) * max_horizon_ + h - 1) * words,
          words};
}

void DecodeOutputColumn(const PrimitivePredictor& predictor, const float* column,
                        const PredictionTruth& truth, int t, DecodedPredictions& out,
                        const TransitionSupport* support) {
  const std::vector<int>& a = *truth.arm_bmu;
  const std::vector<int>& hb = *truth.hand_bmu;
  const int steps = static_cast<int>(a.size());
  const int dims = predictor.target_dims();
  const int horizons = std::max(0, std::min(predictor.horizon(), steps - 1 - t));
  const std::size_t begin = out.arm_bmu.size();
  out.arm_bmu.resize(begin + horizons);
  out.hand_bmu.resize(begin + horizons);
  if (support == nullptr) {
    for (int h = 1; h <= horizons; ++h) {
      predictor.NearestBmus(column + (h - 1) * dims, &out.arm_bmu[begin + h - 1],
                            &out.hand_bmu[begin + h - 1]);
    }
  } else if (horizons > 0) {
    NB_DEMAND(out.support_arm_bmu.size() == begin);
    // The previous step's entries (steps come in order) are the best hints: its horizon
    // h + 1 predicted the same step t + h, else its horizon h the step before. (Any neurons
    // would do: only the search's speed depends on them.)
    const int previous = static_cast<int>(
        std::min<std::size_t>(std::max(0, std::min(predictor.horizon(), steps - t)), begin));
    const std::size_t previous_begin = begin - previous;
    thread_local std::vector<DecodeHints> hints;
    hints.assign(horizons, DecodeHints{});
    for (int h = 1; h <= horizons && h <= previous; ++h) {
      const std::size_t k = previous_begin + (h + 1 <= previous ? h : h - 1);
      hints[h - 1] = {out.arm_bmu[k], out.hand_bmu[k], out.support_arm_bmu[k],
                      out.support_hand_bmu[k]};
    }
    out.support_arm_bmu.resize(begin + horizons);
    out.support_hand_bmu.resize(begin + horizons);
    predictor.NearestAndSupportBmusOfColumn(
        column, horizons, a[t], hb[t], *support, &out.arm_bmu[begin], &out.hand_bmu[begin],
        &out.support_arm_bmu[begin], &out.support_hand_bmu[begin], hints.data());
  }
  for (int h = 1; h <= horizons; ++h) {
    const float* block = column + (h - 1) * dims;
    const std::size_t k = begin + h - 1;
    out.squared_error.push_back(
        SquaredError(block, predictor.arm(), predictor.hand(), a[t + h], hb[t + h]));
    out.snap_error.push_back(
        SquaredError(block, predictor.arm(), predictor.hand(), out.arm_bmu[k], out.hand_bmu[k]));
    if (support == nullptr) continue;
    out.support_snap_error.push_back(SquaredError(block, predictor.arm(), predictor.hand(),
                                                  out.support_arm_bmu[k], out.support_hand_bmu[k]));
  }
}

namespace {

// Entries DecodeOutputColumn appends over a sequence of `steps` steps.
std::size_t DecodedEntries(int steps, int warmup, int horizon) {
  std::size_t n = 0;
  for (int t = warmup; t < steps; ++t) n += std::max(0, std::min(horizon, steps - 1 - t));
  return n;
}

void ReserveDecoded(DecodedPredictions& d, std::size_t n, bool support) {
  d.arm_bmu.reserve(n);
  d.hand_bmu.reserve(n);
  d.squared_error.reserve(n);
  d.snap_error.reserve(n);
  if (!support) return;
  d.support_arm_bmu.reserve(n);
  d.support_hand_bmu.reserve(n);
  d.support_snap_error.reserve(n);
}

}  // namespace

std::vector<DecodedPredictions> DecodePredictions(const std::vector<MatrixXf>& predicted,
                                                  std::span<const PredictionTruth> truth,
                                                  const PrimitivePredictor& predictor,
                                                  int warmup_steps, const Parallelism& parallelism,
                                                  const TransitionSupport* support) {
  NB_DEMAND(predicted.size() == truth.size());
  std::vector<DecodedPredictions> out(truth.size());
#pragma omp parallel for schedule(dynamic, 4) num_threads(parallelism.num_threads())
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const int steps = static_cast<int>(truth[i].arm_bmu->size());
    NB_DEMAND(predicted[i].cols() == std::max(0, steps - warmup_steps));
    ReserveDecoded(out[i], DecodedEntries(steps, warmup_steps, predictor.horizon()),
                   support != nullptr);
    for (int t = warmup_steps; t < steps; ++t) {
      DecodeOutputColumn(predictor, predicted[i].col(t - warmup_steps).data(), truth[i], t, out[i],
                         support);
    }
  }
  return out;
}

std::vector<DecodedPredictions> DecodePrimitivesLockstep(
    const Reservoir& reservoir, const PrimitivePredictor& predictor,
    std::span<const SequenceRef> sequences, std::span<const PredictionTruth> truth,
    const LockstepOptions& options, const Parallelism& parallelism,
    const RidgeReadout* phase_readout, std::vector<std::vector<int>>* phases,
    const TransitionSupport* support) {
  return DecodePrimitivesLockstep(reservoir, predictor, sequences, truth, options, parallelism,
                                  phase_readout, phases, support, AllLockstepGroups());
}

std::vector<DecodedPredictions> DecodePrimitivesLockstep(
    const Reservoir& reservoir, const PrimitivePredictor& predictor,
    std::span<const SequenceRef> sequences, std::span<const PredictionTruth> truth,
    const LockstepOptions& options, const Parallelism& parallelism,
    const RidgeReadout* phase_readout, std::vector<std::vector<int>>* phases,
    const TransitionSupport* support, std::span<const int> groups) {
  NB_DEMAND(truth.size() == sequences.size());
  ValidatePredictionPass(reservoir, predictor, sequences);
  const int warmup = options.warmup_steps;
  std::vector<DecodedPredictions> result(sequences.size());
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    NB_THROW_UNLESS(static_cast<int>(truth[i].arm_bmu->size()) == sequences[i].steps() &&
                        static_cast<int>(truth[i].hand_bmu->size()) == sequences[i].steps(),
                    "prediction: sequence " << i << ": expected one true BMU per step");
    ReserveDecoded(result[i], DecodedEntries(sequences[i].steps(), warmup, predictor.horizon()),
                   support != nullptr);
  }
  // A sequence belongs to one group, and its steps come in order: appends stay in order.
  RunPredictionPass(reservoir, predictor, sequences, options, parallelism, phase_readout, phases,
                    groups, [&](int t, int sequence, const float* column) {
                      DecodeOutputColumn(predictor, column, truth[sequence], t, result[sequence],
                                         support);
                    });
  return result;
}

PredictionEvaluation EvaluatePrediction(const std::vector<MatrixXf>& predicted,
                                        std::span<const PredictionTruth> truth,
                                        const PrimitivePredictor& predictor,
                                        const MarkovChain& arm_chain, const MarkovChain& hand_chain,
                                        const NeuronPhaseTable& phases, MapWidths widths,
                                        int warmup_steps, const Parallelism& parallelism,
                                        const TransitionSupport* support) {
  return EvaluateDecodedPrediction(
      DecodePredictions(predicted, truth, predictor, warmup_steps, parallelism, support), truth,
      predictor, arm_chain, hand_chain, phases, widths, warmup_steps, parallelism);
}

PredictionEvaluation EvaluateDecodedPrediction(const std::vector<DecodedPredictions>& decoded,
                                               std::span<const PredictionTruth> truth,
                                               const PrimitivePredictor& predictor,
                                               const MarkovChain& arm_chain,
                                               const MarkovChain& hand_chain,
                                               const NeuronPhaseTable& phases, MapWidths widths,
                                               int warmup_steps, const Parallelism& parallelism,
                                               const PredictionEvaluation* baselines) {
  NB_DEMAND(decoded.size() == truth.size());
  const int horizon = predictor.horizon();
  NB_DEMAND(baselines == nullptr || (static_cast<int>(baselines->persistence.size()) == horizon &&
                                     static_cast<int>(baselines->markov.size()) == horizon));
  const bool with_baselines = baselines == nullptr;
  const bool with_support = std::any_of(
      decoded.begin(), decoded.end(), [](const DecodedPredictions& d) { return d.has_support(); });
  const int dims = predictor.target_dims();
  const SomCodebook& arm = predictor.arm();
  const SomCodebook& hand = predictor.hand();
  // [trial][method * H + h - 1] (model, persistence, Markov, support), merged in trial order
  // afterwards.
  std::vector<std::vector<HorizonSums>> per_trial(truth.size(),
                                                  std::vector<HorizonSums>(4 * horizon));
  auto score = [&](HorizonSums& s, int arm_bmu, int hand_bmu, double squared_error,
                   double snap_error, int arm_now, int hand_now, int arm_true, int hand_true,
                   int phase_true) {
    ++s.samples;
    s.arm_changes += arm_true != arm_now;
    s.hand_changes += hand_true != hand_now;
    s.arm_change_hits += arm_true != arm_now && arm_bmu == arm_true;
    s.hand_change_hits += hand_true != hand_now && hand_bmu == hand_true;
    s.arm_stays += arm_bmu == arm_now;
    s.hand_stays += hand_bmu == hand_now;
    s.snap_error += snap_error;
    s.arm_hits += arm_bmu == arm_true;
    s.hand_hits += hand_bmu == hand_true;
    s.both_hits += arm_bmu == arm_true && hand_bmu == hand_true;
    s.phase_hits += phases.Dominant(arm_bmu, hand_bmu) == phase_true;
    s.arm_distance += GridDistance(arm_bmu, arm_true, widths.arm);
    s.hand_distance += GridDistance(hand_bmu, hand_true, widths.hand);
    s.squared_error += squared_error;
  };
#pragma omp parallel for schedule(dynamic, 4) num_threads(parallelism.num_threads())
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const std::vector<int>& a = *truth[i].arm_bmu;
    const std::vector<int>& hb = *truth[i].hand_bmu;
    const std::vector<int>& ph = *truth[i].phase;
    const int steps = static_cast<int>(a.size());
    const DecodedPredictions& d = decoded[i];
    NB_DEMAND(d.size() == DecodedEntries(steps, warmup_steps, horizon));
    NB_DEMAND(!with_support || d.support_arm_bmu.size() == d.size());
    VectorXf neuron_vector(dims);
    auto error_of = [&](int arm_bmu, int hand_bmu, int arm_true, int hand_true) {
      neuron_vector.head(arm.dims()) = arm.codebook.col(arm_bmu);
      neuron_vector.tail(hand.dims()) = hand.codebook.col(hand_bmu);
      return SquaredError(neuron_vector.data(), arm, hand, arm_true, hand_true);
    };
    std::size_t k = 0;
    for (int t = warmup_steps; t < steps; ++t) {
      for (int h = 1; h <= horizon && t + h < steps; ++h, ++k) {
        const int at = a[t + h], ht = hb[t + h], pt = ph[t + h];
        score(per_trial[i][h - 1], d.arm_bmu[k], d.hand_bmu[k], d.squared_error[k],
              d.snap_error[k], a[t], hb[t], at, ht, pt);
        if (with_support) {
          score(per_trial[i][3 * horizon + h - 1], d.support_arm_bmu[k], d.support_hand_bmu[k],
                d.squared_error[k], d.support_snap_error[k], a[t], hb[t], at, ht, pt);
        }
        if (!with_baselines) continue;
        score(per_trial[i][horizon + h - 1], a[t], hb[t], error_of(a[t], hb[t], at, ht), 0.0,
              a[t], hb[t], at, ht, pt);
        const int ma = arm_chain.Predict(a[t], h), mh = hand_chain.Predict(hb[t], h);
        score(per_trial[i][2 * horizon + h - 1], ma, mh, error_of(ma, mh, at, ht), 0.0, a[t],
              hb[t], at, ht, pt);
      }
    }
  }
  std::vector<HorizonSums> total(4 * horizon);
  for (const std::vector<HorizonSums>& t : per_trial) {
    for (int k = 0; k < 4 * horizon; ++k) total[k].Add(t[k]);
  }
  PredictionEvaluation e;
  for (int h = 1; h <= horizon; ++h) {
    e.model.push_back(Finish(total[h - 1], h, dims));
    if (with_support) e.support.push_back(Finish(total[3 * horizon + h - 1], h, dims));
    if (!with_baselines) continue;
    e.persistence.push_back(Finish(total[horizon + h - 1], h, dims));
    e.markov.push_back(Finish(total[2 * horizon + h - 1], h, dims));
  }
  if (!with_baselines) {
    e.persistence = baselines->persistence;
    e.markov = baselines->markov;
  }
  return e;
}

}  // namespace nicobench::esn
