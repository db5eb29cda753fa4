#include "core/esn/prediction_statistics.h"

#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "core/common/check.h"
#include "core/common/label_counts.h"
#include "core/common/random.h"
#include "core/esn/group_reduction.h"
#include "tests/core/esn/esn_test_data.h"

namespace nicobench::esn {
namespace {

using Sequences = testing::LabelledSequences;

// Trials of very different lengths: empty, shorter than the warm-up, shorter than warm-up
// plus horizon (tails only), and long ones.
Sequences MakeSequences(int count, int dims, std::uint64_t seed) {
  return testing::MakeLabelledSequences(count, dims, seed, 50, {{3, 0}, {4, 2}, {5, 7}});
}

Reservoir MakeReservoir(int units, int dims) {
  ReservoirConfig c;
  c.units = units;
  c.spectral_radius = 0.9;
  c.leak = 0.5;
  c.connectivity = 0.2;
  c.seed = 9;
  return Reservoir::Create(c, dims);
}

MatrixXd Lower(const MatrixXd& m) { return m.triangularView<Eigen::Lower>(); }

// The reference: one all-double accumulator of the extended samples [x; u] with their
// targets, every step t >= warm-up with t + H < steps, trials stepped alone.
RidgeAccumulator DirectEquations(const Reservoir& r, const Sequences& s, int target_dims,
                                 int horizon, bool readout_input, int warmup) {
  const int inputs = readout_input ? r.input_dims() : 0;
  RidgeAccumulator acc(r.units() + inputs, target_dims * horizon, true, 256, XtxPrecision::kDouble);
  VectorXf sample(r.units() + inputs), y(target_dims * horizon);
  for (const MatrixXf& u : s.inputs) {
    const MatrixXf states = StatesStepByStep(r, u);
    for (int t = warmup; t + horizon < u.cols(); ++t) {
      sample.head(r.units()) = states.col(t);
      if (inputs > 0) sample.tail(inputs) = u.col(t);
      for (int h = 1; h <= horizon; ++h) {
        y.segment((h - 1) * target_dims, target_dims) = u.col(t + h).head(target_dims);
      }
      acc.AddTarget(sample.data(), y.data());
    }
  }
  acc.Flush();
  return acc;
}

// With the shared block in double, the assembled equations are the all-double ones up to
// the rounding of the sums' order and of the tails' subtraction; with and without u.
TEST(PredictionStatisticsTest, EquationsEqualADirectDoubleAccumulation) {
  const Sequences s = MakeSequences(30, 6, 1);
  const Reservoir r = MakeReservoir(40, 6);
  LockstepOptions o;
  o.batch_size = 4;
  o.xtx_precision = XtxPrecision::kDouble;
  for (bool readout_input : {true, false}) {
    TrainingStatistics stats = CollectTrainingStatistics(r, s.refs, kPhaseCount, true,
                                                         {4, 3, readout_input}, o, Parallelism(2));
    RidgeAccumulator got = stats.PredictionEquations();
    const RidgeAccumulator want = DirectEquations(r, s, 4, 3, readout_input, o.warmup_steps);
    ASSERT_EQ(got.samples(), want.samples());
    ASSERT_EQ(got.units(), want.units());
    ASSERT_EQ(got.features(), want.features());
    const double scale = want.xtx_lower().cwiseAbs().maxCoeff();
    EXPECT_LT((Lower(got.xtx_lower()) - Lower(want.xtx_lower())).cwiseAbs().maxCoeff(),
              1e-12 * scale);
    EXPECT_LT((got.xty() - want.xty()).cwiseAbs().maxCoeff(),
              1e-12 * want.xty().cwiseAbs().maxCoeff());
    EXPECT_EQ(stats.prediction.samples() + stats.prediction.tail_samples(), stats.phase.samples());
  }
}

// The narrow blocks in mixed precision: float block sums added in double. With small
// integers every float chain is exact, so they equal the double sums bit for bit; with
// random samples they agree to float rounding over one block (relative ~1e-6), for full
// and partial blocks.
TEST(PredictionStatisticsTest, MixedNarrowBlocksAreFloatBlockSumsInDouble) {
  const int units = 11, inputs = 3, outputs = 4, samples = 23;
  for (bool integers : {true, false}) {
    Rng rng(integers ? 7 : 8, 0);
    auto draw = [&] {
      return integers ? static_cast<float>(static_cast<int>(rng.UniformInt(9)) - 4)
                      : static_cast<float>(rng.Normal());
    };
    MatrixXf x(units, samples), u(inputs, samples), y(outputs, samples);
    for (MatrixXf* m : {&x, &u, &y}) {
      for (int i = 0; i < m->size(); ++i) m->data()[i] = draw();
    }
    PredictionStatistics mixed(units, inputs, outputs, true, /*block=*/5, XtxPrecision::kMixed);
    PredictionStatistics exact(units, inputs, outputs, true, /*block=*/5, XtxPrecision::kDouble);
    RidgeAccumulator phase_mixed(units, 1, true, 5, XtxPrecision::kMixed);
    RidgeAccumulator phase_exact(units, 1, true, 5, XtxPrecision::kDouble);
    for (int t = 0; t < samples; ++t) {
      mixed.Add(x.col(t).data(), u.col(t).data(), y.col(t).data());
      exact.Add(x.col(t).data(), u.col(t).data(), y.col(t).data());
      phase_mixed.Add(x.col(t).data(), 0);
      phase_exact.Add(x.col(t).data(), 0);
    }
    const RidgeAccumulator m = mixed.NormalEquations(phase_mixed);
    const RidgeAccumulator e = exact.NormalEquations(phase_exact);
    // The u rows of X^T X and every row of X^T Y come from the narrow blocks (the lower
    // triangle: the upper part is unspecified).
    const MatrixXd mu = Lower(m.xtx_lower()).block(units, 0, inputs, units + inputs);
    const MatrixXd eu = Lower(e.xtx_lower()).block(units, 0, inputs, units + inputs);
    if (integers) {
      EXPECT_EQ(m.xty(), e.xty());
      EXPECT_EQ(Lower(m.xtx_lower()), Lower(e.xtx_lower()));
    } else {
      const double scale = e.xty().cwiseAbs().maxCoeff();
      EXPECT_LT((m.xty() - e.xty()).cwiseAbs().maxCoeff(), 1e-6 * scale);
      EXPECT_NE(m.xty(), e.xty());  // float rounding shows somewhere
      EXPECT_LT((mu - eu).cwiseAbs().maxCoeff(), 1e-6 * eu.cwiseAbs().maxCoeff());
    }
    // The bias row is the sum of the targets.
    for (int j = 0; j < outputs; ++j) {
      EXPECT_NEAR(m.xty()(units + inputs, j), y.row(j).cast<double>().sum(), 1e-4);
    }
  }
}

// The recognition sums of the fused pass are CollectRidgeStatistics's bit for bit, in both
// precisions, and the whole pass does not depend on the thread count.
TEST(PredictionStatisticsTest, RecognitionSumsAreBitIdenticalAndThreadIndependent) {
  const Sequences s = MakeSequences(70, 5, 2);
  const Reservoir r = MakeReservoir(37, 5);
  for (XtxPrecision precision : {XtxPrecision::kMixed, XtxPrecision::kDouble}) {
    LockstepOptions o;
    o.batch_size = 3;
    o.xtx_precision = precision;
    RidgeAccumulator alone = CollectRidgeStatistics(r, s.refs, kPhaseCount, true, o, Parallelism(1));
    TrainingStatistics one =
        CollectTrainingStatistics(r, s.refs, kPhaseCount, true, {3, 5, true}, o, Parallelism(1));
    TrainingStatistics two =
        CollectTrainingStatistics(r, s.refs, kPhaseCount, true, {3, 5, true}, o, Parallelism(2));
    EXPECT_EQ(Lower(one.phase.xtx_lower()), Lower(alone.xtx_lower()));
    EXPECT_EQ(one.phase.xty(), alone.xty());
    EXPECT_EQ(one.phase.samples(), alone.samples());
    EXPECT_EQ(Lower(two.phase.xtx_lower()), Lower(alone.xtx_lower()));
    RidgeAccumulator e1 = one.PredictionEquations(), e2 = two.PredictionEquations();
    EXPECT_EQ(Lower(e1.xtx_lower()), Lower(e2.xtx_lower()));
    EXPECT_EQ(e1.xty(), e2.xty());
  }
}

// The group partials are reused after a reset: the total equals eight fresh accumulators
// merged in group order, bit for bit (mixed precision, where any change of order shows).
TEST(PredictionStatisticsTest, ReusedPartialsEqualFreshOnes) {
  const Sequences s = MakeSequences(90, 4, 3);
  const Reservoir r = MakeReservoir(29, 4);
  LockstepOptions o;
  o.batch_size = 2;
  const std::vector<std::vector<int>> groups = LockstepGroups(s.refs, o.batch_size);
  std::vector<RidgeAccumulator> fresh;
  for (int g = 0; g < kLockstepGroups; ++g) {
    fresh.emplace_back(r.units(), kPhaseCount, true, 256, o.xtx_precision);
    RunLockstep(r, s.refs, groups[g], o.batch_size,
                [&](int t, int active, const float* z, const int* seq) {
                  if (t < o.warmup_steps) return;
                  for (int j = 0; j < active; ++j) {
                    fresh[g].Add(z + static_cast<long>(j) * r.column_stride(), s.labels[seq[j]][t]);
                  }
                });
  }
  for (int g = 1; g < kLockstepGroups; ++g) fresh[0].Merge(fresh[g]);
  for (int threads : {1, 2}) {
    RidgeAccumulator pooled =
        CollectRidgeStatistics(r, s.refs, kPhaseCount, true, o, Parallelism(threads));
    EXPECT_EQ(Lower(pooled.xtx_lower()), Lower(fresh[0].xtx_lower())) << threads;
    EXPECT_EQ(pooled.xty(), fresh[0].xty()) << threads;
  }
}

// The merge order of ReduceGroupsInOrder is the group order whatever the threads. On one
// thread only two partials are made (the total and one reused for every later group); on two,
// how many depends on the timing (a thread held up on group 0 leaves the other one a partial
// per group), so only the order is checked there.
struct OrderRecorder {
  std::vector<int> order;
  void Merge(OrderRecorder& other) { order.insert(order.end(), other.order.begin(), other.order.end()); }
  void Reset() { order.clear(); }
};

TEST(PredictionStatisticsTest, GroupsAreMergedInOrder) {
  for (int threads : {1, 2}) {
    int made = 0;
    const OrderRecorder total = ReduceGroupsInOrder<OrderRecorder>(
        8, Parallelism(threads), [&] {
#pragma omp atomic
          ++made;
          return OrderRecorder{};
        },
        [](int g, OrderRecorder& acc) { acc.order.push_back(g); });
    EXPECT_EQ(total.order, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7})) << threads;
    if (threads == 1) {
      EXPECT_EQ(made, 2);
    }
    EXPECT_LE(made, 8) << threads;
  }
}

// Sums are additive: two halves' statistics merged give the whole pass's equations.
TEST(PredictionStatisticsTest, MergedHalvesEqualTheWhole) {
  const Sequences s = MakeSequences(40, 5, 4);
  const Reservoir r = MakeReservoir(31, 5);
  LockstepOptions o;
  o.xtx_precision = XtxPrecision::kDouble;
  const std::span<const SequenceRef> all(s.refs);
  TrainingStatistics whole =
      CollectTrainingStatistics(r, all, kPhaseCount, true, {5, 2, true}, o, Parallelism(2));
  TrainingStatistics first = CollectTrainingStatistics(r, all.first(17), kPhaseCount, true,
                                                       {5, 2, true}, o, Parallelism(2));
  TrainingStatistics second = CollectTrainingStatistics(r, all.subspan(17), kPhaseCount, true,
                                                        {5, 2, true}, o, Parallelism(2));
  first.Merge(second);
  RidgeAccumulator a = whole.PredictionEquations(), b = first.PredictionEquations();
  ASSERT_EQ(a.samples(), b.samples());
  EXPECT_LT((Lower(a.xtx_lower()) - Lower(b.xtx_lower())).cwiseAbs().maxCoeff(),
            1e-12 * a.xtx_lower().cwiseAbs().maxCoeff());
  EXPECT_LT((a.xty() - b.xty()).cwiseAbs().maxCoeff(), 1e-12 * a.xty().cwiseAbs().maxCoeff());
}

// A data-parallel pass: each share of the groups collected apart, its sums copied through
// FromSums (as sent to another rank) and merged in group order, gives the whole pass's
// statistics bit for bit, with the default mixed precision.
TEST(PredictionStatisticsTest, GroupSharesCopiedAndMergedInOrderEqualTheWhole) {
  const Sequences s = MakeSequences(40, 5, 6);
  const Reservoir r = MakeReservoir(31, 5);
  const LockstepOptions o;
  const std::span<const SequenceRef> all(s.refs);
  const PredictionTargets targets{5, 2, true};
  TrainingStatistics whole =
      CollectTrainingStatistics(r, all, kPhaseCount, true, targets, o, Parallelism(2));
  const std::vector<std::vector<int>> share = {{0, 3, 4, 7}, {1, 2, 5, 6}};
  std::vector<std::optional<TrainingStatistics>> by_group(kLockstepGroups);
  for (int k = 0; k < 2; ++k) {
    std::vector<TrainingStatistics> part = CollectGroupTrainingStatistics(
        r, all, kPhaseCount, true, targets, o, Parallelism(k + 1), share[k]);
    ASSERT_EQ(part.size(), share[k].size());
    for (std::size_t i = 0; i < part.size(); ++i) {
      const RidgeAccumulator& phase = part[i].phase;
      const PredictionStatistics& p = part[i].prediction;
      const RidgeAccumulator& tail = p.tail();
      by_group[share[k][i]].emplace(TrainingStatistics{
          RidgeAccumulator::FromSums(phase.units(), phase.bias(), Lower(phase.xtx_lower()),
                                     phase.xty(), phase.samples(), phase.precision()),
          PredictionStatistics::FromSums(
              p.units(), p.inputs(), p.outputs(), p.bias(), p.cross(), p.side_gram(),
              RidgeAccumulator::FromSums(tail.units(), tail.bias(), Lower(tail.xtx_lower()),
                                         tail.xty(), tail.samples(), tail.precision()),
              p.samples())});
    }
  }
  std::optional<TrainingStatistics> total = std::move(by_group[0]);
  for (int g = 1; g < kLockstepGroups; ++g) total->Merge(*by_group[g]);
  EXPECT_EQ(Lower(total->phase.xtx_lower()), Lower(whole.phase.xtx_lower()));
  EXPECT_EQ(total->phase.xty(), whole.phase.xty());
  RidgeAccumulator a = whole.PredictionEquations(), b = total->PredictionEquations();
  EXPECT_EQ(a.samples(), b.samples());
  EXPECT_GT(a.samples(), 0);
  EXPECT_EQ(Lower(a.xtx_lower()), Lower(b.xtx_lower()));
  EXPECT_EQ(a.xty(), b.xty());
}

TEST(PredictionStatisticsTest, RejectsBadTargetsAndLabels) {
  Sequences s = MakeSequences(6, 4, 5);
  const Reservoir r = MakeReservoir(16, 4);
  const LockstepOptions o;
  const Parallelism p(1);
  EXPECT_THROW(CollectTrainingStatistics(r, s.refs, kPhaseCount, true, {4, 0, true}, o, p),
               InputError);
  EXPECT_THROW(CollectTrainingStatistics(r, s.refs, kPhaseCount, true, {5, 2, true}, o, p),
               InputError);
  EXPECT_THROW(CollectTrainingStatistics(r, s.refs, kPhaseCount, true, {0, 2, true}, o, p),
               InputError);
  s.labels[1][0] = kPhaseCount;
  EXPECT_THROW(CollectTrainingStatistics(r, s.refs, kPhaseCount, true, {4, 2, true}, o, p),
               InputError);
  s.refs[2].labels = nullptr;
  EXPECT_THROW(CollectTrainingStatistics(r, s.refs, kPhaseCount, true, {4, 2, true}, o, p),
               InputError);
}

}  // namespace
}  // namespace nicobench::esn
