#include "core/esn/state_collection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <optional>
#include <span>

#include "core/common/check.h"
#include "core/common/random.h"
#include "tests/core/esn/esn_test_data.h"

namespace nicobench::esn {
namespace {

using Sequences = testing::LabelledSequences;

// Trials of very different lengths, including ones shorter than the warm-up and empty.
Sequences MakeSequences(int count, int dims, std::uint64_t seed) {
  return testing::MakeLabelledSequences(count, dims, seed, 40, {{3, 0}, {4, 2}});
}

Reservoir MakeReservoir(int units, int dims) {
  ReservoirConfig c;
  c.units = units;
  c.spectral_radius = 0.95;
  c.leak = 0.4;
  c.connectivity = 0.2;
  c.seed = 5;
  return Reservoir::Create(c, dims);
}

// Lockstep-batched states are bit-identical to stepping each trial alone (which also
// shows the state is reset at each trial start: neighbours in a batch do not leak in).
TEST(StateCollectionTest, LockstepStatesEqualStepByStepStates) {
  const Sequences s = MakeSequences(23, 7, 1);
  for (int units : {13, 64}) {
    const Reservoir r = MakeReservoir(units, 7);
    for (int batch : {1, 4, 5, 64}) {
      LockstepOptions o;
      o.batch_size = batch;
      const std::vector<MatrixXf> lockstep = CollectStates(r, s.refs, o, Parallelism(2));
      for (int i = 0; i < 23; ++i) {
        const MatrixXf alone = StatesStepByStep(r, s.inputs[i]);
        ASSERT_EQ(lockstep[i].cols(), alone.cols());
        // memcmp must not see the null data of an empty matrix.
        EXPECT_TRUE(alone.size() == 0 || std::memcmp(lockstep[i].data(), alone.data(),
                                                     alone.size() * sizeof(float)) == 0)
            << "units " << units << " batch " << batch << " trial " << i;
      }
    }
  }
}

TEST(StateCollectionTest, WarmupStepsAreExcludedExactly) {
  const Sequences s = MakeSequences(31, 5, 2);
  const Reservoir r = MakeReservoir(20, 5);
  for (int warmup : {0, 1, 5}) {
    LockstepOptions o;
    o.warmup_steps = warmup;
    o.batch_size = 8;
    std::int64_t expected = 0;
    std::vector<std::int64_t> per_class(27, 0);
    for (const auto& labels : s.labels) {
      for (std::size_t t = warmup; t < labels.size(); ++t) {
        ++expected;
        ++per_class[labels[t]];
      }
    }
    RidgeAccumulator acc = CollectRidgeStatistics(r, s.refs, 27, true, o, Parallelism(1));
    EXPECT_EQ(acc.samples(), expected);
    EXPECT_EQ(CountScoredSteps(s.refs, warmup), expected);
    // The bias feature counts samples per class in X^T Y's last row.
    for (int c = 0; c < 27; ++c) EXPECT_EQ(acc.xty()(20, c), per_class[c]) << c;
    const RidgeReadout readout = SolveRidge(acc, 1e-3);
    const auto predictions = PredictLockstep(r, readout, s.refs, o, Parallelism(1));
    for (int i = 0; i < 31; ++i) {
      EXPECT_EQ(static_cast<int>(predictions[i].size()),
                std::max<int>(0, static_cast<int>(s.labels[i].size()) - warmup));
    }
  }
}

// The training statistics equal those from states collected one trial at a time.
TEST(StateCollectionTest, StatisticsMatchStatesFromSingleTrials) {
  const Sequences s = MakeSequences(12, 4, 3);
  const Reservoir r = MakeReservoir(16, 4);
  MatrixXd xtx = MatrixXd::Zero(16, 16);
  for (int i = 0; i < 12; ++i) {
    const MatrixXf states = StatesStepByStep(r, s.inputs[i]);
    for (int t = LockstepOptions().warmup_steps; t < states.cols(); ++t) {
      xtx += states.col(t).cast<double>() * states.col(t).cast<double>().transpose();
    }
  }
  // Double: to rounding; mixed: states are in [-1, 1], so each element of a 256-sample
  // float block is within 256 x 2^-24 x 256 of its exact sum.
  for (XtxPrecision precision : {XtxPrecision::kDouble, XtxPrecision::kMixed}) {
    LockstepOptions o;
    o.xtx_precision = precision;
    RidgeAccumulator acc = CollectRidgeStatistics(r, s.refs, 27, false, o, Parallelism(1));
    const MatrixXd got = acc.xtx_lower().selfadjointView<Eigen::Lower>();
    const double blocks = std::ceil(static_cast<double>(acc.samples()) / 256.0);
    const double tolerance =
        precision == XtxPrecision::kDouble ? 1e-9 : blocks * 256 * 256 * std::ldexp(1.0, -24);
    EXPECT_LT((got - xtx).cwiseAbs().maxCoeff(), tolerance);
  }
}

TEST(StateCollectionTest, OneAndTwoThreadsGiveIdenticalResults) {
  const Sequences s = MakeSequences(100, 6, 4);
  const Reservoir r = MakeReservoir(40, 6);
  LockstepOptions o;
  o.batch_size = 6;
  RidgeAccumulator one = CollectRidgeStatistics(r, s.refs, 27, true, o, Parallelism(1));
  RidgeAccumulator two = CollectRidgeStatistics(r, s.refs, 27, true, o, Parallelism(2));
  const MatrixXd l1 = one.xtx_lower().triangularView<Eigen::Lower>();
  const MatrixXd l2 = two.xtx_lower().triangularView<Eigen::Lower>();
  EXPECT_EQ(l1, l2);
  EXPECT_EQ(one.xty(), two.xty());
  const RidgeReadout readout = SolveRidge(one, 1e-4);
  EXPECT_EQ(PredictLockstep(r, readout, s.refs, o, Parallelism(1)),
            PredictLockstep(r, readout, s.refs, o, Parallelism(2)));
}

// The sequences as a rank that holds the inputs of `groups` only sees them: the others'
// inputs are 0 x steps placeholders (SequenceRef).
std::vector<SequenceRef> HoldingOnly(const Sequences& s, std::span<const int> groups,
                                     int batch_size, std::vector<MatrixXf>* placeholders) {
  const std::vector<std::vector<int>> members = LockstepGroups(s.refs, batch_size);
  std::vector<bool> held(s.refs.size(), false);
  for (int g : groups) {
    for (int i : members[g]) held[i] = true;
  }
  placeholders->clear();
  for (const MatrixXf& u : s.inputs) placeholders->emplace_back(0, u.cols());
  std::vector<SequenceRef> refs = s.refs;
  for (std::size_t i = 0; i < refs.size(); ++i) {
    if (!held[i]) refs[i].inputs = &(*placeholders)[i];
  }
  return refs;
}

// What a data-parallel run does: each share of whole groups collected on its own, holding
// the inputs of its groups' sequences only, the groups' sums carried as plain matrices
// (FromSums) and merged in group order.
TEST(StateCollectionTest, GroupSharesMergedInGroupOrderGiveTheSameBits) {
  const Sequences s = MakeSequences(100, 6, 6);
  const Reservoir r = MakeReservoir(40, 6);
  LockstepOptions o;
  o.batch_size = 5;
  RidgeAccumulator whole = CollectRidgeStatistics(r, s.refs, 27, true, o, Parallelism(2));
  const RidgeReadout readout = SolveRidge(whole, 1e-4);
  const std::vector<std::vector<int>> predicted =
      PredictLockstep(r, readout, s.refs, o, Parallelism(2));
  // Two shares of the groups (interleaved, contiguous, one empty), put back in group order.
  const std::vector<std::vector<int>> shares[] = {
      {{0, 2, 4, 6}, {1, 3, 5, 7}}, {{0, 1, 2}, {3, 4, 5, 6, 7}}, {{}, AllLockstepGroups()}};
  for (const std::vector<std::vector<int>>& share : shares) {
    std::vector<std::optional<RidgeAccumulator>> by_group(kLockstepGroups);
    for (int k = 0; k < 2; ++k) {
      std::vector<MatrixXf> placeholders;
      const std::vector<SequenceRef> held = HoldingOnly(s, share[k], o.batch_size, &placeholders);
      std::vector<RidgeAccumulator> part =
          CollectGroupRidgeStatistics(r, held, 27, true, o, Parallelism(k + 1), share[k]);
      ASSERT_EQ(part.size(), share[k].size());
      for (std::size_t i = 0; i < part.size(); ++i)
        by_group[share[k][i]].emplace(std::move(part[i]));
    }
    std::optional<RidgeAccumulator> total;
    for (const std::optional<RidgeAccumulator>& slot : by_group) {
      ASSERT_TRUE(slot.has_value());
      const RidgeAccumulator& g = *slot;
      RidgeAccumulator copy = RidgeAccumulator::FromSums(
          g.units(), g.bias(), g.xtx_lower().triangularView<Eigen::Lower>(), g.xty(), g.samples(),
          g.precision());
      if (total) {
        total->Merge(copy);
      } else {
        total.emplace(std::move(copy));
      }
    }
    const MatrixXd a = whole.xtx_lower().triangularView<Eigen::Lower>();
    const MatrixXd b = total->xtx_lower().triangularView<Eigen::Lower>();
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
    EXPECT_EQ(whole.xty(), total->xty());
    EXPECT_EQ(whole.samples(), total->samples());
    EXPECT_EQ(SolveRidge(*total, 1e-4).w_out(), readout.w_out());

    // Predictions of a share: its groups' sequences as in the whole pass, the others -1.
    std::vector<MatrixXf> placeholders;
    const std::vector<SequenceRef> held = HoldingOnly(s, share[1], o.batch_size, &placeholders);
    const std::vector<std::vector<int>> some =
        PredictLockstep(r, readout, held, o, Parallelism(1), share[1]);
    const std::vector<std::vector<int>> members = LockstepGroups(s.refs, o.batch_size);
    std::vector<bool> mine(s.refs.size(), false);
    for (int g : share[1]) {
      for (int i : members[g]) mine[i] = true;
    }
    for (std::size_t i = 0; i < s.refs.size(); ++i) {
      ASSERT_EQ(some[i].size(), predicted[i].size());
      if (mine[i]) {
        EXPECT_EQ(some[i], predicted[i]) << i;
      } else {
        EXPECT_TRUE(std::all_of(some[i].begin(), some[i].end(), [](int p) { return p == -1; }));
      }
    }
  }
}

// What cutting a group further would cost (a run split over more than kLockstepGroups
// ranks): each group's batches in two parts, each part summed alone and the parts merged
// in order. The sums change in their rounding only: at double precision by about 1e-16
// relative (W_out within 1e-12), with the mixed-precision X^T X (float blocks of 256
// samples, which the cut moves) by about 1e-8, which the solve amplifies in W_out. So past
// 8 ranks per run, equality with one process would be lost.
TEST(StateCollectionTest, CuttingAGroupChangesTheSumsInTheirRoundingOnly) {
  const Sequences s = MakeSequences(400, 6, 8);
  const Reservoir r = MakeReservoir(40, 6);
  LockstepOptions o;
  o.batch_size = 5;
  const std::vector<std::vector<int>> groups = LockstepGroups(s.refs, o.batch_size);
  for (XtxPrecision precision : {XtxPrecision::kDouble, XtxPrecision::kMixed}) {
    o.xtx_precision = precision;
    RidgeAccumulator whole = CollectRidgeStatistics(r, s.refs, 27, true, o, Parallelism(1));
    std::optional<RidgeAccumulator> cut;
    for (const std::vector<int>& group : groups) {
      const std::size_t half = (group.size() / o.batch_size / 2) * o.batch_size;
      for (int part = 0; part < 2; ++part) {
        const std::span<const int> members(group.data() + (part == 0 ? 0 : half),
                                           part == 0 ? half : group.size() - half);
        RidgeAccumulator acc(r.units(), 27, true, /*block=*/256, precision);
        RunLockstep(r, s.refs, members, o.batch_size,
                    [&](int t, int active, const float* z, const int* seq) {
                      if (t < o.warmup_steps) return;
                      for (int j = 0; j < active; ++j) {
                        acc.Add(z + static_cast<long>(j) * r.column_stride(),
                                (*s.refs[seq[j]].labels)[t]);
                      }
                    });
        acc.Flush();
        if (cut) {
          cut->Merge(acc);
        } else {
          cut.emplace(std::move(acc));
        }
      }
    }
    ASSERT_EQ(cut->samples(), whole.samples());
    const MatrixXd a = whole.xtx_lower().triangularView<Eigen::Lower>();
    const MatrixXd b = cut->xtx_lower().triangularView<Eigen::Lower>();
    const double relative = (a - b).cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff();
    const double xty_relative =
        (whole.xty() - cut->xty()).cwiseAbs().maxCoeff() / whole.xty().cwiseAbs().maxCoeff();
    EXPECT_LT(xty_relative, precision == XtxPrecision::kDouble ? 1e-14 : 1e-5);
    if (precision == XtxPrecision::kDouble) {
      EXPECT_LT(relative, 1e-14);
    } else {
      EXPECT_GT(relative, 0.0);  // the float blocks moved: not the same bits
      EXPECT_LT(relative, 1e-5);
    }
    const MatrixXd w_whole = SolveRidge(whole, 1e-4).w_out();
    const MatrixXd w_cut = SolveRidge(*cut, 1e-4).w_out();
    const double w_relative =
        (w_whole - w_cut).cwiseAbs().maxCoeff() / w_whole.cwiseAbs().maxCoeff();
    if (precision == XtxPrecision::kDouble) {
      EXPECT_LT(w_relative, 1e-12);
    }
    std::cout << "cut groups, " << (precision == XtxPrecision::kDouble ? "double" : "mixed")
              << ": X^T X max relative difference " << relative << ", W_out " << w_relative << "\n";
  }
}

TEST(StateCollectionTest, RejectsMismatchedInputs) {
  const Sequences s = MakeSequences(3, 6, 5);
  const Reservoir r = MakeReservoir(10, 5);
  EXPECT_THROW(CollectStates(r, s.refs, {}, Parallelism(1)), InputError);
  const Reservoir ok = MakeReservoir(10, 6);
  std::vector<int> short_labels = {1};
  std::vector<SequenceRef> bad = {{&s.inputs[0], &short_labels}};
  if (s.inputs[0].cols() != 1) {
    EXPECT_THROW(CollectRidgeStatistics(ok, bad, 27, true, {}, Parallelism(1)), InputError);
  }
}

}  // namespace
}  // namespace nicobench::esn
