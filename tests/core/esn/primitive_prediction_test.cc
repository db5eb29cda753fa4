#include "core/esn/primitive_prediction.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <memory>
#include <utility>

#include "core/common/check.h"
#include "core/common/isa.h"
#include "core/common/random.h"
#include "core/esn/imagination.h"
#include "core/esn/prediction_statistics.h"
#include "core/esn/primitive_stream.h"
#include "core/esn/simd_kernels.h"
#include "tests/core/esn/esn_test_data.h"

namespace nicobench::esn {
namespace {

// A tiny hand-made chain: 0->1 (x3), 1->2 (x2), 1->1 (x1), 2->0 (x1); state 3 never seen.
TEST(MarkovChainTest, CountsTransitionsAndPropagates) {
  const std::vector<int> a = {0, 1, 2, 0, 1, 2}, b = {0, 1, 1};
  const MarkovChain chain({&a, &b}, 4, 3);
  EXPECT_EQ(chain.transitions(), 7);
  EXPECT_EQ(chain.Predict(0, 1), 1);
  EXPECT_EQ(chain.Predict(1, 1), 2);  // 2/3 against 1/3
  EXPECT_EQ(chain.Predict(2, 1), 0);
  EXPECT_EQ(chain.Predict(0, 2), 2);  // via 1: {2: 2/3, 1: 1/3}
  EXPECT_EQ(chain.Predict(0, 3), 0);  // {0: 2/3, 2: 2/9, 1: 1/9}
  EXPECT_EQ(chain.Predict(3, 1), 3);  // never left: stays
  EXPECT_EQ(chain.Predict(3, 3), 3);
  const std::vector<int> bad = {0, 4};
  EXPECT_THROW(MarkovChain({&bad}, 4, 1), InputError);
}

// The support of e_s T^h on the same chain, by hand.
TEST(MarkovChainTest, ReachableStatesAreTheSupportOfThePropagation) {
  const std::vector<int> a = {0, 1, 2, 0, 1, 2}, b = {0, 1, 1};
  const MarkovChain chain({&a, &b}, 4, 3);
  using V = std::vector<int>;
  auto reach = [&](int s, int h) {
    const std::span<const int> r = chain.Reachable(s, h);
    return V(r.begin(), r.end());
  };
  EXPECT_EQ(reach(0, 1), V({1}));
  EXPECT_EQ(reach(0, 2), V({1, 2}));
  EXPECT_EQ(reach(0, 3), V({0, 1, 2}));  // 1->1->1, 1->1->2, 1->2->0
  EXPECT_EQ(reach(1, 1), V({1, 2}));
  EXPECT_EQ(reach(2, 1), V({0}));
  EXPECT_EQ(reach(2, 2), V({1}));
  EXPECT_EQ(reach(3, 1), V({3}));  // never left: stays
  EXPECT_EQ(reach(3, 3), V({3}));
}

// The support decoder on a hand-made chain and 1-D maps: the nearest neuron among those the
// chain reaches from the current BMU in h steps, plus the current BMU.
TEST(MarkovChainTest, SupportDecoderPicksTheNearestReachableNeuron) {
  SomCodebook arm, hand;
  arm.codebook.resize(1, 4);
  arm.codebook << 0.0f, 1.0f, 2.0f, 3.0f;
  hand.codebook.resize(1, 2);
  hand.codebook << 0.0f, 1.0f;
  arm.mean = hand.mean = VectorXf::Zero(1);
  arm.stddev = hand.stddev = VectorXf::Ones(1);
  // Arm: 0->1, 1->{1, 2}, 2->0, 3 never seen; hand: 0->0 only, 1 never seen.
  const std::vector<int> a = {0, 1, 2, 0, 1, 2}, b = {0, 1, 1};
  const std::vector<int> h0 = {0, 0, 0};
  const MarkovChain arm_chain({&a, &b}, 4, 3), hand_chain({&h0}, 2, 3);
  const TransitionSupport support{&arm_chain, &hand_chain};
  // A readout of one unit with zero weights: only the decoder matters here.
  const PrimitivePredictor predictor(RidgeReadout(1, false, MatrixXd::Zero(1, 3 * 2)), arm, hand,
                                     3);
  const float block[2] = {2.9f, 0.8f};
  int pa = -1, ph = -1;
  predictor.NearestBmus(block, &pa, &ph);
  EXPECT_EQ(pa, 3);
  EXPECT_EQ(ph, 1);
  predictor.SupportBmus(block, 1, 0, 0, support, &pa, &ph);
  EXPECT_EQ(pa, 1);  // {1} + current 0
  EXPECT_EQ(ph, 0);  // {0} + current 0
  predictor.SupportBmus(block, 2, 0, 1, support, &pa, &ph);
  EXPECT_EQ(pa, 2);  // {1, 2} + 0
  EXPECT_EQ(ph, 1);  // hand 1 never left: {1} + current 1
  predictor.SupportBmus(block, 1, 2, 0, support, &pa, &ph);
  EXPECT_EQ(pa, 2);  // {0} + current 2: the current BMU is always a candidate
  predictor.SupportBmus(block, 3, 3, 0, support, &pa, &ph);
  EXPECT_EQ(pa, 3);
}

// The support masks are Reachable plus the state itself, bit for bit.
TEST(MarkovChainTest, SupportMaskIsReachablePlusTheState) {
  Rng rng(8, 0);
  std::vector<int> walk;
  for (int t = 0; t < 3000; ++t) walk.push_back(static_cast<int>(rng.UniformInt(70)));
  const MarkovChain chain({&walk}, 130, 3);  // states 70..129 never seen: they stay
  ASSERT_EQ(chain.mask_words(), 3);
  for (int s = 0; s < 130; ++s) {
    for (int h = 1; h <= 3; ++h) {
      std::vector<std::uint64_t> expected(3, 0);
      for (int to : chain.Reachable(s, h)) expected[to / 64] |= std::uint64_t{1} << (to % 64);
      expected[s / 64] |= std::uint64_t{1} << (s % 64);
      const std::span<const std::uint64_t> mask = chain.SupportMask(s, h);
      ASSERT_EQ(std::vector<std::uint64_t>(mask.begin(), mask.end()), expected) << s << " " << h;
    }
  }
}

// The one-pass kernel of the support decoder, both ISA copies: FindBmu's neuron of all and
// FindBmuAmong's among the mask's neurons, whichever neurons bound the searches, on
// exact ties and map sizes that leave 16-, 8-lane and scalar remainders; infinite or NaN
// distances are left to the caller.
TEST(SimdKernelsTest, OnePassDecoderEqualsFindBmuAndFindBmuAmong) {
  using Kernel =
      bool (*)(const float*, int, int, const float*, const std::uint64_t*, int, int, int*, int*);
  std::vector<Kernel> kernels = {&v3::NearestAndMaskedNearest};
#if defined(NICOBENCH_HAVE_V4_KERNELS)
  if (CpuHasV4()) kernels.push_back(&v4::NearestAndMaskedNearest);
#endif
  Rng rng(9, 0);
  int checked = 0;
  for (const int neurons : {1, 5, 8, 16, 37, 63, 64, 65, 324, 1225}) {
    const int dims = neurons % 2 == 0 ? 9 : 13;
    SomCodebook som;
    som.codebook.resize(dims, neurons);
    for (int i = 0; i < som.codebook.size(); ++i) {
      som.codebook.data()[i] = static_cast<float>(rng.Uniform(-1, 1));
    }
    // Duplicated neurons: exact ties, to be broken to the lowest index.
    for (int i = 3; i + 2 < neurons; i += 7) som.codebook.col(i + 2) = som.codebook.col(i);
    som.mean = VectorXf::Zero(dims);
    som.stddev = VectorXf::Ones(dims);
    const MatrixXf wt = som.codebook.transpose();
    const int words = (neurons + 63) / 64;
    for (int trial = 0; trial < 60; ++trial) {
      VectorXf x(dims);
      for (int k = 0; k < dims; ++k) x[k] = static_cast<float>(rng.Uniform(-1.5, 1.5));
      if (trial % 5 == 0) x = som.codebook.col(static_cast<int>(rng.UniformInt(neurons)));
      if (trial == 7) x.setConstant(1e30f);  // every distance +inf
      std::vector<std::uint64_t> mask(words, 0);
      std::vector<int> among;
      const double density = trial % 4 == 0 ? 0.02 : trial % 4 == 1 ? 0.3 : 0.9;
      for (int i = 0; i < neurons; ++i) {
        if (rng.Uniform() < density) among.push_back(i);
      }
      if (trial % 6 == 0) among = {neurons - 1};
      if (among.empty()) among.push_back(static_cast<int>(rng.UniformInt(neurons)));
      // The guess: a neuron of the mask; on a duplicated pair, the later twin (the earlier
      // one must still win the tie).
      int guess = among[rng.UniformInt(among.size())];
      int any_guess = trial % 3 == 0 ? guess : static_cast<int>(rng.UniformInt(neurons));
      if (trial % 5 == 0 && neurons > 5) {
        const int j = 3 + 7 * static_cast<int>(rng.UniformInt((neurons - 6) / 7 + 1));
        x = som.codebook.col(j);
        among = {j, j + 2};
        guess = any_guess = j + 2;
      }
      for (int i : among) mask[i / 64] |= std::uint64_t{1} << (i % 64);
      for (Kernel kernel : kernels) {
        int nearest = -1, masked = -1;
        if (trial == 7) {  // no finite minimum: the caller's scalar scans decide
          EXPECT_FALSE(kernel(wt.data(), neurons, dims, x.data(), mask.data(), any_guess, guess,
                              &nearest, &masked));
          continue;
        }
        ASSERT_TRUE(kernel(wt.data(), neurons, dims, x.data(), mask.data(), any_guess, guess,
                           &nearest, &masked));
        ASSERT_EQ(nearest, FindBmu(som, x.data())) << neurons << " " << trial;
        ASSERT_EQ(masked, FindBmuAmong(som, among, -1, x.data())) << neurons << " " << trial;
        ++checked;
      }
    }
    VectorXf nan_x = VectorXf::Zero(dims);
    nan_x[0] = std::numeric_limits<float>::quiet_NaN();
    const std::vector<std::uint64_t> all(words, ~std::uint64_t{0});
    for (Kernel kernel : kernels) {
      int nearest = -1, masked = -1;
      EXPECT_FALSE(
          kernel(wt.data(), neurons, dims, nan_x.data(), all.data(), 0, 0, &nearest, &masked));
    }
  }
  EXPECT_GE(checked, 600);
}

// The many-query kernels, both ISA copies: every query (1 to 11 of them, past the 8 that go
// through the codebook together) gets the neurons of its own one-query call, with its own
// mask and guesses, on exact ties, and so does the nearest-only kernel; a query with no
// finite minimum is undecided alone.
TEST(SimdKernelsTest, ManyQueryDecoderGivesEachQueryItsOwnCall) {
  using One =
      bool (*)(const float*, int, int, const float*, const std::uint64_t*, int, int, int*, int*);
  using Many = void (*)(const float*, int, int, const float*, int, int, const std::uint64_t* const*,
                        const int*, const int*, int*, int*, bool*);
  using NearestOnly =
      void (*)(const float*, int, int, const float*, int, int, const int*, int*, bool*);
  struct Kernels {
    One one;
    Many many;
    NearestOnly nearest_only;
  };
  std::vector<Kernels> kernels = {
      {&v3::NearestAndMaskedNearest, &v3::NearestAndMaskedNearestMany, &v3::NearestNeuronsMany}};
#if defined(NICOBENCH_HAVE_V4_KERNELS)
  if (CpuHasV4()) {
    kernels.push_back(
        {&v4::NearestAndMaskedNearest, &v4::NearestAndMaskedNearestMany, &v4::NearestNeuronsMany});
  }
#endif
  Rng rng(10, 0);
  int checked = 0;
  for (const int neurons : {5, 16, 37, 324, 1225}) {
    const int dims = neurons % 2 == 0 ? 9 : 13;
    MatrixXf codebook(dims, neurons);
    for (int i = 0; i < codebook.size(); ++i) codebook.data()[i] = static_cast<float>(rng.Normal());
    for (int i = 3; i + 2 < neurons; i += 7) codebook.col(i + 2) = codebook.col(i);  // ties
    const MatrixXf wt = codebook.transpose();
    const int words = (neurons + 63) / 64;
    for (int queries = 1; queries <= 11; ++queries) {
      const int stride = dims + 3;  // queries apart by more than their dims, as in a column
      VectorXf x(stride * queries);
      std::vector<std::vector<std::uint64_t>> mask_words(queries);
      std::vector<const std::uint64_t*> masks(queries);
      std::vector<int> guesses(queries), masked_guesses(queries);
      for (int q = 0; q < queries; ++q) {
        for (int k = 0; k < stride; ++k) x[q * stride + k] = static_cast<float>(rng.Normal());
        if (q % 3 == 1) x.segment(q * stride, dims) = codebook.col(rng.UniformInt(neurons));
        if (q == 4) x.segment(q * stride, dims).setConstant(1e30f);  // every distance +inf
        mask_words[q].assign(words, 0);
        masked_guesses[q] = static_cast<int>(rng.UniformInt(neurons));
        for (int i = 0; i < neurons; ++i) {
          if (i == masked_guesses[q] || rng.Uniform() < 0.1 * (q % 4 + 1)) {
            mask_words[q][i / 64] |= std::uint64_t{1} << (i % 64);
          }
        }
        masks[q] = mask_words[q].data();
        guesses[q] = static_cast<int>(rng.UniformInt(neurons));
      }
      for (const Kernels& k : kernels) {
        std::vector<int> nearest(queries, -1), masked(queries, -1), alone(queries, -1);
        std::unique_ptr<bool[]> decided(new bool[queries]), decided_alone(new bool[queries]);
        k.many(wt.data(), neurons, dims, x.data(), stride, queries, masks.data(), guesses.data(),
               masked_guesses.data(), nearest.data(), masked.data(), decided.get());
        // The nearest neurons alone, bounded by the guesses only.
        k.nearest_only(wt.data(), neurons, dims, x.data(), stride, queries, guesses.data(),
                       alone.data(), decided_alone.get());
        for (int q = 0; q < queries; ++q) {
          int n1 = -1, m1 = -1;
          const bool d1 = k.one(wt.data(), neurons, dims, x.data() + q * stride, masks[q],
                                guesses[q], masked_guesses[q], &n1, &m1);
          ASSERT_EQ(decided[q], d1) << neurons << " " << queries << " " << q;
          ASSERT_EQ(decided_alone[q], d1) << neurons << " " << queries << " " << q;
          ASSERT_EQ(d1, q != 4);
          if (!d1) continue;
          ASSERT_EQ(nearest[q], n1) << neurons << " " << queries << " " << q;
          ASSERT_EQ(masked[q], m1) << neurons << " " << queries << " " << q;
          ASSERT_EQ(alone[q], n1) << neurons << " " << queries << " " << q;
          ++checked;
        }
      }
    }
  }
  EXPECT_GE(checked, 5 * 60);
}

TEST(NeuronPhaseTableTest, DominantPhaseSumsBothMaps) {
  NeuronPhaseTable t(3, 2, 4);
  t.Add(0, 0, 1);
  t.Add(0, 0, 1);
  t.Add(0, 1, 2);
  t.Add(1, 1, 3);
  EXPECT_EQ(t.Dominant(0, 0), 1);  // 2/3 + 1
  EXPECT_EQ(t.Dominant(1, 1), 3);  // 1 + 1/2 against 0 + 1/2
  EXPECT_EQ(t.Dominant(2, 0), 1);  // only the hand neuron won steps
  EXPECT_EQ(t.Dominant(2, 1), 2);  // tie 2 vs 3 -> lowest
  NeuronPhaseTable empty(1, 1, 4);
  EXPECT_EQ(empty.Dominant(0, 0), -1);
}

struct Data {
  testing::SyntheticProblem problem;
  InputEncoder encoder;
  std::vector<EncodedTrial> encoded;
  TrialSplit split;
  std::vector<MatrixXf> inputs;  // ctx-all, every trial
  std::vector<SequenceRef> train, test;
};

Data MakeData(int trials) {
  testing::SyntheticProblem p = testing::MakeSyntheticProblem(trials, 23);
  std::vector<int> actions;
  for (const RawTrialSteps& t : p.trials) actions.push_back(t.action);
  TrialSplit split = StratifiedSplit(actions, 0.8, 1);
  InputEncoder encoder(p.arm, p.hand, FitDistanceNormaliser(p.trials, split.train));
  Data s{std::move(p), std::move(encoder), {}, std::move(split), {}, {}, {}};
  for (const RawTrialSteps& t : s.problem.trials) s.encoded.push_back(EncodeTrial(s.encoder, t));
  for (const EncodedTrial& e : s.encoded) s.inputs.push_back(BuildInputs(s.encoder, e, Context::kAll));
  for (int i : s.split.train) s.train.push_back({&s.inputs[i], nullptr});
  for (int i : s.split.test) s.test.push_back({&s.inputs[i], nullptr});
  return s;
}

Reservoir MakeReservoir(int dims) {
  ReservoirConfig c;
  c.units = 48;
  c.spectral_radius = 0.9;
  c.seed = 5;
  return Reservoir::Create(c, dims);
}

// The lockstep statistics solve the same ridge problem as explicit X (states) and Y (the SOM
// rows of u(t+1..t+H)) on the samples t >= warm-up, t + H < steps. The shared x block in
// double here: the same problem up to rounding.
TEST(PrimitivePredictionTest, LockstepStatisticsMatchExplicitProblem) {
  const Data s = MakeData(40);
  const Reservoir reservoir = MakeReservoir(s.encoder.dims(Context::kAll));
  const int d = s.encoder.bmu_dims(), horizon = 3;
  LockstepOptions options;
  options.batch_size = 5;
  options.xtx_precision = XtxPrecision::kDouble;
  RidgeAccumulator acc = CollectPredictionStatistics(reservoir, s.train, d, horizon, true,
                                                     options, Parallelism(2));
  std::vector<VectorXf> xs, ys;
  for (const SequenceRef& r : s.train) {
    const MatrixXf states = StatesStepByStep(reservoir, *r.inputs);
    for (int t = options.warmup_steps; t + horizon < r.inputs->cols(); ++t) {
      xs.push_back(states.col(t));
      VectorXf y(d * horizon);
      for (int h = 1; h <= horizon; ++h) y.segment((h - 1) * d, d) = r.inputs->col(t + h).head(d);
      ys.push_back(y);
    }
  }
  ASSERT_EQ(acc.samples(), static_cast<std::int64_t>(xs.size()));
  MatrixXf x(xs.size(), reservoir.units()), y(ys.size(), d * horizon);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    x.row(i) = xs[i].transpose();
    y.row(i) = ys[i].transpose();
  }
  const RidgeReadout lockstep = SolveRidge(acc, 1e-3);
  const RidgeReadout direct = FitRidgeVector(x, y, true, 1e-3);
  EXPECT_LT((lockstep.w_out() - direct.w_out()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_THROW(CollectPredictionStatistics(reservoir, s.train, d, 0, true, options, Parallelism(1)),
               InputError);

  // The extended readout [x(t); u(t)]: the same against explicit X = [states; inputs], and its
  // outputs on a state column equal W_out^T [x; u; 1].
  RidgeAccumulator ext = CollectPredictionStatistics(reservoir, s.train, d, horizon, true, options,
                                                     Parallelism(2), /*readout_input=*/true);
  const int dims = reservoir.input_dims();
  MatrixXf xu(xs.size(), reservoir.units() + dims);
  std::size_t row = 0;
  for (const SequenceRef& r : s.train) {
    for (int t = options.warmup_steps; t + horizon < r.inputs->cols(); ++t, ++row) {
      xu.row(row) << xs[row].transpose(), r.inputs->col(t).transpose();
    }
  }
  const RidgeReadout extended = SolveRidgeExtended(ext, reservoir.units(), 1e-3);
  EXPECT_EQ(extended.inputs(), dims);
  const MatrixXd direct_w = FitRidgeVector(xu, y, true, 1e-3).w_out();
  EXPECT_LT((extended.w_out() - direct_w).cwiseAbs().maxCoeff(), 1e-6);

  // The default mixed precision (float block sums in the shared x block and the narrow
  // blocks): W_out moves along the ill-conditioned directions of [x; u], the fitted outputs
  // on the training samples stay within 1e-3 of the outputs' range.
  options.xtx_precision = XtxPrecision::kMixed;
  RidgeAccumulator mixed = CollectPredictionStatistics(reservoir, s.train, d, horizon, true,
                                                       options, Parallelism(2), true);
  const RidgeReadout mixed_readout = SolveRidgeExtended(mixed, reservoir.units(), 1e-3);
  MatrixXd design(xu.rows(), xu.cols() + 1);
  design << xu.cast<double>(), VectorXd::Ones(xu.rows());
  const MatrixXd fitted = design * direct_w;
  const double deviation = (design * mixed_readout.w_out() - fitted).cwiseAbs().maxCoeff();
  EXPECT_LT(deviation, 1e-3 * fitted.cwiseAbs().maxCoeff()) << deviation;
  ReservoirState state(reservoir);
  state.Step(s.train[0].inputs->col(0));
  VectorXf out(extended.padded_classes());
  extended.Outputs(state.column(), reservoir.column_stride(), 1, out.data());
  VectorXd features(reservoir.units() + dims + 1);
  features << state.x().cast<double>(), s.train[0].inputs->col(0).cast<double>(), 1.0;
  const VectorXd expected = extended.w_out().transpose() * features;
  EXPECT_LT((out.head(expected.size()).cast<double>() - expected).cwiseAbs().maxCoeff(), 1e-4);
}

// One shared pass gives the recognition readout's statistics and phases exactly as the
// recognition functions do on their own.
TEST(PrimitivePredictionTest, SharedPassEqualsRecognitionPass) {
  const Data s = MakeData(40);
  const Reservoir reservoir = MakeReservoir(s.encoder.dims(Context::kAll));
  std::vector<SequenceRef> labelled, test;
  for (int i : s.split.train) labelled.push_back({&s.inputs[i], &s.encoded[i].phase});
  for (int i : s.split.test) test.push_back({&s.inputs[i], &s.encoded[i].phase});
  RidgeAccumulator alone =
      CollectRidgeStatistics(reservoir, labelled, kPhaseCount, true, {}, Parallelism(2));
  RidgeAccumulator shared(reservoir.units(), kPhaseCount, true);
  RidgeAccumulator targets = CollectPredictionStatistics(
      reservoir, labelled, s.encoder.bmu_dims(), 2, true, {}, Parallelism(2), false, &shared);
  EXPECT_EQ(shared.samples(), alone.samples());
  EXPECT_EQ(shared.xtx_lower().triangularView<Eigen::Lower>().toDenseMatrix(),
            alone.xtx_lower().triangularView<Eigen::Lower>().toDenseMatrix());
  EXPECT_EQ(shared.xty(), alone.xty());
  const RidgeReadout phase = SolveRidge(alone, 1e-4);
  const PrimitivePredictor predictor(SolveRidge(targets, 1e-3), s.encoder.arm(), s.encoder.hand(),
                                     2);
  std::vector<std::vector<int>> phases;
  PredictPrimitivesLockstep(reservoir, predictor, test, {}, Parallelism(2), &phase, &phases);
  EXPECT_EQ(phases, PredictLockstep(reservoir, phase, test, {}, Parallelism(1)));
}

struct Trained {
  Reservoir reservoir;
  RidgeReadout phase_readout;
  PrimitivePredictor predictor;
  NeuronPhaseTable phases;
};

Trained Train(const Data& s, int horizon) {
  Reservoir reservoir = MakeReservoir(s.encoder.dims(Context::kAll));
  std::vector<SequenceRef> labelled;
  for (int i : s.split.train) labelled.push_back({&s.inputs[i], &s.encoded[i].phase});
  RidgeAccumulator phase_acc =
      CollectRidgeStatistics(reservoir, labelled, kPhaseCount, true, {}, Parallelism(1));
  RidgeAccumulator acc = CollectPredictionStatistics(reservoir, s.train, s.encoder.bmu_dims(),
                                                     horizon, true, {}, Parallelism(1),
                                                     /*readout_input=*/true);
  NeuronPhaseTable phases(s.encoder.arm().neurons(), s.encoder.hand().neurons());
  for (int i : s.split.train) {
    const EncodedTrial& e = s.encoded[i];
    for (int t = 0; t < e.steps(); ++t) phases.Add(e.arm_bmu[t], e.hand_bmu[t], e.phase[t]);
  }
  return {std::move(reservoir), SolveRidge(phase_acc, 1e-4),
          PrimitivePredictor(SolveRidgeExtended(acc, reservoir.units(), 1e-3), s.encoder.arm(),
                             s.encoder.hand(), horizon),
          std::move(phases)};
}

// The Markov chains of the training trials' arm and hand BMUs, up to `horizon`.
struct Chains {
  MarkovChain arm;
  MarkovChain hand;
};

Chains TrainingChains(const Data& s, int horizon) {
  std::vector<const std::vector<int>*> arm_seqs, hand_seqs;
  for (int i : s.split.train) {
    arm_seqs.push_back(&s.encoded[i].arm_bmu);
    hand_seqs.push_back(&s.encoded[i].hand_bmu);
  }
  return {MarkovChain(arm_seqs, s.encoder.arm().neurons(), horizon),
          MarkovChain(hand_seqs, s.encoder.hand().neurons(), horizon)};
}

// A predictor of horizon 2 trained on 40 synthetic trials, with its training chains as the
// support decoder's.
struct TrainedDecoders {
  Data s = MakeData(40);
  Trained m = Train(s, 2);
  Chains chains = TrainingChains(s, 2);
  TransitionSupport support{&chains.arm, &chains.hand};
};

// The test trials' truth, in test order.
std::vector<PredictionTruth> TestTruth(const Data& s) {
  std::vector<PredictionTruth> truth;
  for (int i : s.split.test) {
    truth.push_back({&s.encoded[i].arm_bmu, &s.encoded[i].hand_bmu, &s.encoded[i].phase});
  }
  return truth;
}

// Raw frames in one at a time: the streaming forecast equals the lockstep batch outputs bit
// for bit, and its BMUs are the outputs' nearest neurons.
TEST(PrimitivePredictionTest, StreamingEqualsBatch) {
  const Data s = MakeData(60);
  const Trained m = Train(s, 4);
  const std::vector<MatrixXf> batch =
      PredictPrimitivesLockstep(m.reservoir, m.predictor, s.test, {}, Parallelism(2));
  const Chains chains = TrainingChains(s, 4);
  const TransitionSupport support{&chains.arm, &chains.hand};
  PredictingRecognizer stream(m.reservoir, m.phase_readout, m.predictor, m.phases, s.encoder,
                              Context::kAll, kDefaultStride, kDefaultWarmupSteps, &support);
  const std::vector<DecodedPredictions> decoded = DecodePredictions(
      batch, TestTruth(s), m.predictor, kDefaultWarmupSteps, Parallelism(2), &support);
  const int rows = m.predictor.output_rows();
  int support_differs = 0;
  std::int64_t compared = 0;
  for (std::size_t k = 0; k < s.split.test.size(); ++k) {
    const RawTrialSteps& raw = s.problem.trials[s.split.test[k]];
    std::size_t entry = 0;  // into decoded[k]: (t, h) with t + h < steps, t outer
    stream.Reset();
    for (int st = 0; st < raw.steps(); ++st) {
      for (int f = 0; f < kDefaultStride; ++f) {
        const PrimitiveForecast& fc = stream.Push(raw.arm.col(st).data(), raw.hand.col(st).data(),
                                                  {raw.action, raw.distance[st], raw.contact[st]});
        EXPECT_EQ(fc.phase.stepped, f == 0);
      }
      if (st < kDefaultWarmupSteps) continue;
      ASSERT_EQ(std::memcmp(stream.outputs(), batch[k].col(st - kDefaultWarmupSteps).data(),
                            sizeof(float) * rows),
                0)
          << "trial " << k << " step " << st;
      int a = 0, h = 0;
      m.predictor.NearestBmus(batch[k].col(st - kDefaultWarmupSteps).data() +
                                  2 * m.predictor.target_dims(),
                              &a, &h);
      EXPECT_EQ(stream.forecast().arm_bmu[2], a);
      EXPECT_EQ(stream.forecast().hand_bmu[2], h);
      // The support decoder from the streamed current BMUs: the batch decoding's.
      const PrimitiveForecast& fc = stream.forecast();
      ASSERT_EQ(fc.phase.arm_bmu, s.encoded[s.split.test[k]].arm_bmu[st]);
      for (int hz = 0; hz < 4 && st + hz + 1 < raw.steps(); ++hz, ++entry) {
        ASSERT_EQ(fc.support_arm_bmu[hz], decoded[k].support_arm_bmu[entry]) << k << " " << st;
        ASSERT_EQ(fc.support_hand_bmu[hz], decoded[k].support_hand_bmu[entry]) << k << " " << st;
        EXPECT_EQ(fc.support_phase_at[hz],
                  m.phases.Dominant(fc.support_arm_bmu[hz], fc.support_hand_bmu[hz]));
        support_differs += fc.support_arm_bmu[hz] != fc.arm_bmu[hz];
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(support_differs, 0);  // the support restricts somewhere
}

// The predictor's nearest neurons (transposed, 8 at a time) are FindBmu's on every block,
// including blocks far from any neuron and exactly on one.
TEST(PrimitivePredictionTest, NearestBmusEqualFindBmu) {
  const TrainedDecoders d;
  const Trained& m = d.m;
  const Chains& chains = d.chains;
  const TransitionSupport& support = d.support;
  const SomCodebook& arm = d.s.encoder.arm();
  const SomCodebook& hand = d.s.encoder.hand();
  int small_supports = 0;
  Rng rng(3, 0);
  VectorXf block(arm.dims() + hand.dims());
  for (int trial = 0; trial < 500; ++trial) {
    const double scale = trial % 3 == 0 ? 10.0 : 1.0;
    for (int i = 0; i < block.size(); ++i) block[i] = static_cast<float>(scale * rng.Normal());
    if (trial % 7 == 0) {
      block.head(arm.dims()) = arm.codebook.col(trial % arm.neurons());
      block.tail(hand.dims()) = hand.codebook.col(trial % hand.neurons());
    }
    // No finite distance: the decoders' scalar fall-back.
    if (trial == 11) block.setConstant(1e30f);
    if (trial == 13) block[2] = block[arm.dims() + 1] = std::numeric_limits<float>::quiet_NaN();
    int a = -1, h = -1;
    m.predictor.NearestBmus(block.data(), &a, &h);
    ASSERT_EQ(a, FindBmu(arm, block.data())) << trial;
    ASSERT_EQ(h, FindBmu(hand, block.data() + arm.dims())) << trial;
    // The support decoder (small supports one by one, large ones through all distances) is
    // FindBmuAmong on the chain's support, whichever route it takes.
    const int now_a = trial % arm.neurons(), now_h = trial % hand.neurons(), hz = 1 + trial % 2;
    m.predictor.SupportBmus(block.data(), hz, now_a, now_h, support, &a, &h);
    ASSERT_EQ(a, FindBmuAmong(arm, chains.arm.Reachable(now_a, hz), now_a, block.data())) << trial;
    ASSERT_EQ(
        h, FindBmuAmong(hand, chains.hand.Reachable(now_h, hz), now_h, block.data() + arm.dims()))
        << trial;
    small_supports += chains.arm.Reachable(now_a, hz).size() * 4 < std::size_t(arm.neurons());
    int na = -1, nh = -1, sa = -1, sh = -1;
    m.predictor.NearestAndSupportBmus(block.data(), hz, now_a, now_h, support, &na, &nh, &sa, &sh);
    ASSERT_EQ(na, FindBmu(arm, block.data())) << trial;
    ASSERT_EQ(nh, FindBmu(hand, block.data() + arm.dims())) << trial;
    ASSERT_EQ(sa, a) << trial;
    ASSERT_EQ(sh, h) << trial;
    // Hints (any neurons, of the support or not) change no neuron.
    const DecodeHints hints{static_cast<int>(rng.UniformInt(arm.neurons())),
                            static_cast<int>(rng.UniformInt(hand.neurons())),
                            static_cast<int>(rng.UniformInt(arm.neurons())),
                            static_cast<int>(rng.UniformInt(hand.neurons()))};
    m.predictor.NearestAndSupportBmus(block.data(), hz, now_a, now_h, support, &na, &nh, &sa, &sh,
                                      hints);
    ASSERT_EQ(na, FindBmu(arm, block.data())) << trial;
    ASSERT_EQ(nh, FindBmu(hand, block.data() + arm.dims())) << trial;
    ASSERT_EQ(sa, a) << trial;
    ASSERT_EQ(sh, h) << trial;
  }
  EXPECT_GT(small_supports, 0);
  EXPECT_LT(small_supports, 500);
}

// A whole output column's horizons decoded together (DecodeOutputColumn's and the streaming
// predictor's route) give each horizon the neurons of its own NearestAndSupportBmus call,
// whatever the hints, also when fewer horizons than the predictor's are asked for.
TEST(PrimitivePredictionTest, ColumnDecodingEqualsOneCallPerHorizon) {
  const TrainedDecoders d;
  const Trained& m = d.m;
  const TransitionSupport& support = d.support;
  const SomCodebook& arm = d.s.encoder.arm();
  const SomCodebook& hand = d.s.encoder.hand();
  const int horizon = m.predictor.horizon(), dims = m.predictor.target_dims();
  ASSERT_EQ(horizon, 2);
  Rng rng(4, 0);
  VectorXf column(horizon * dims);
  for (int trial = 0; trial < 300; ++trial) {
    for (int i = 0; i < column.size(); ++i) column[i] = static_cast<float>(rng.Normal());
    if (trial % 5 == 0) column.head(arm.dims()) = arm.codebook.col(trial % arm.neurons());
    if (trial == 7) column.setConstant(1e30f);  // the scalar fall-back
    const int now_a = static_cast<int>(rng.UniformInt(arm.neurons()));
    const int now_h = static_cast<int>(rng.UniformInt(hand.neurons()));
    const int horizons = 1 + trial % horizon;
    std::vector<DecodeHints> hints(horizons);
    for (DecodeHints& h : hints) {
      if (trial % 2 == 0) continue;  // none
      h = {static_cast<int>(rng.UniformInt(arm.neurons())),
           static_cast<int>(rng.UniformInt(hand.neurons())),
           static_cast<int>(rng.UniformInt(arm.neurons())),
           static_cast<int>(rng.UniformInt(hand.neurons()))};
    }
    std::vector<int> na(horizons), nh(horizons), sa(horizons), sh(horizons);
    m.predictor.NearestAndSupportBmusOfColumn(column.data(), horizons, now_a, now_h, support,
                                              na.data(), nh.data(), sa.data(), sh.data(),
                                              trial % 3 == 0 ? nullptr : hints.data());
    for (int h = 1; h <= horizons; ++h) {
      int a = -1, b = -1, c = -1, d = -1;
      m.predictor.NearestAndSupportBmus(column.data() + (h - 1) * dims, h, now_a, now_h, support,
                                        &a, &b, &c, &d);
      ASSERT_EQ(na[h - 1], a) << trial << " " << h;
      ASSERT_EQ(nh[h - 1], b) << trial << " " << h;
      ASSERT_EQ(sa[h - 1], c) << trial << " " << h;
      ASSERT_EQ(sh[h - 1], d) << trial << " " << h;
    }
  }
}

// Blocks decoded together to their nearest neurons (the imagination's nearest-neuron loops)
// are NearestBmus's, whatever the guesses, past the 64 blocks of one call and on blocks
// with no finite distance.
TEST(PrimitivePredictionTest, NearestBmusOfBlocksEqualNearestBmus) {
  const TrainedDecoders d;
  const Trained& m = d.m;
  const SomCodebook& arm = d.s.encoder.arm();
  const SomCodebook& hand = d.s.encoder.hand();
  const int dims = m.predictor.target_dims(), ld = dims + 5, count = 150;
  Rng rng(5, 0);
  MatrixXf blocks(ld, count);
  for (int i = 0; i < blocks.size(); ++i) blocks.data()[i] = static_cast<float>(rng.Normal());
  blocks.col(3).head(arm.dims()) = arm.codebook.col(1);
  blocks.col(70).setConstant(1e30f);
  blocks(2, 71) = std::numeric_limits<float>::quiet_NaN();
  std::vector<int> guess_arm(count), guess_hand(count), arm_bmu(count), hand_bmu(count);
  for (int q = 0; q < count; ++q) {
    guess_arm[q] = static_cast<int>(rng.UniformInt(arm.neurons()));
    guess_hand[q] = static_cast<int>(rng.UniformInt(hand.neurons()));
  }
  m.predictor.NearestBmusOfBlocks(blocks.data(), ld, count, guess_arm.data(), guess_hand.data(),
                                  arm_bmu.data(), hand_bmu.data());
  for (int q = 0; q < count; ++q) {
    int a = -1, h = -1;
    m.predictor.NearestBmus(blocks.col(q).data(), &a, &h);
    ASSERT_EQ(arm_bmu[q], a) << q;
    ASSERT_EQ(hand_bmu[q], h) << q;
    ASSERT_EQ(a, FindBmu(arm, blocks.col(q).data())) << q;
  }
}

// On the synthetic task the metrics are in range, the readout beats persistence on RMSE, and the evaluation does not depend on the thread count.
TEST(PrimitivePredictionTest, EvaluationBeatsPersistenceAndIsThreadIndependent) {
  const Data s = MakeData(120);
  const Trained m = Train(s, 3);
  const std::vector<MatrixXf> batch =
      PredictPrimitivesLockstep(m.reservoir, m.predictor, s.test, {}, Parallelism(1));
  const Chains chains = TrainingChains(s, 3);
  const MarkovChain& arm_chain = chains.arm;
  const MarkovChain& hand_chain = chains.hand;
  std::vector<PredictionTruth> truth;
  for (int i : s.split.test) {
    truth.push_back({&s.encoded[i].arm_bmu, &s.encoded[i].hand_bmu, &s.encoded[i].phase});
  }
  const PredictionEvaluation e1 = EvaluatePrediction(batch, truth, m.predictor, arm_chain,
                                                     hand_chain, m.phases, {9, 6},
                                                     kDefaultWarmupSteps, Parallelism(1));
  const PredictionEvaluation e2 = EvaluatePrediction(batch, truth, m.predictor, arm_chain,
                                                     hand_chain, m.phases, {9, 6},
                                                     kDefaultWarmupSteps, Parallelism(2));
  ASSERT_EQ(e1.model.size(), 3u);
  for (int h = 0; h < 3; ++h) {
    EXPECT_EQ(e1.model[h].rmse, e2.model[h].rmse);
    EXPECT_EQ(e1.markov[h].arm_top1, e2.markov[h].arm_top1);
    EXPECT_GT(e1.model[h].samples, 100);
    EXPECT_GE(e1.model[h].both_top1, 0.0);
    EXPECT_LE(e1.model[h].both_top1, std::min(e1.model[h].arm_top1, e1.model[h].hand_top1));
    EXPECT_GE(e1.persistence[h].arm_grid_distance, 0.0);
    // Persistence is right exactly where the BMU stays, and always predicts the BMU at t.
    EXPECT_NEAR(e1.persistence[h].arm_top1, 1.0 - e1.persistence[h].arm_change_fraction, 1e-12);
    EXPECT_NEAR(e1.persistence[h].hand_top1, 1.0 - e1.persistence[h].hand_change_fraction, 1e-12);
    EXPECT_EQ(e1.persistence[h].arm_change_top1, 0.0);
    EXPECT_EQ(e1.persistence[h].arm_predicted_stay, 1.0);
    EXPECT_EQ(e1.persistence[h].snap_rmse, 0.0);
    EXPECT_EQ(e1.markov[h].snap_rmse, 0.0);
    // The change fraction is a property of the truth; the model's hits on change steps are
    // part of its hits, and its vector lies off the neurons.
    EXPECT_EQ(e1.model[h].arm_change_fraction, e1.persistence[h].arm_change_fraction);
    EXPECT_GT(e1.model[h].arm_change_fraction, 0.0);
    EXPECT_LE(e1.model[h].arm_change_top1 * e1.model[h].arm_change_fraction,
              e1.model[h].arm_top1 + 1e-12);
    EXPECT_GT(e1.model[h].snap_rmse, 0.0);
    EXPECT_EQ(e1.model[h].arm_change_top1, e2.model[h].arm_change_top1);
  }
  // Ridge minimises the squared error of the vector: it beats persistence on RMSE at every h
  // (phases last many steps here, so persistence stays strong on top-1 at h = 1).
  for (int h = 0; h < 3; ++h) EXPECT_LT(e1.model[h].rmse, e1.persistence[h].rmse) << h;
}

// The test pass that decodes as it goes gives DecodePredictions of the stored outputs bit
// for bit (and the same phases), on 1 and 2 threads, and the scoring of the decoding is
// EvaluatePrediction's.
TEST(PrimitivePredictionTest, DecodingPassEqualsDecodedBatchOutputs) {
  const Data s = MakeData(60);
  const Trained m = Train(s, 3);
  std::vector<PredictionTruth> truth;
  for (int i : s.split.test) {
    truth.push_back({&s.encoded[i].arm_bmu, &s.encoded[i].hand_bmu, &s.encoded[i].phase});
  }
  std::vector<std::vector<int>> batch_phases, phases;
  const std::vector<MatrixXf> batch = PredictPrimitivesLockstep(
      m.reservoir, m.predictor, s.test, {}, Parallelism(1), &m.phase_readout, &batch_phases);
  const Chains chains = TrainingChains(s, 3);
  const MarkovChain& arm_chain = chains.arm;
  const MarkovChain& hand_chain = chains.hand;
  const TransitionSupport support{&arm_chain, &hand_chain};
  const std::vector<DecodedPredictions> reference =
      DecodePredictions(batch, truth, m.predictor, kDefaultWarmupSteps, Parallelism(1), &support);
  std::size_t entries = 0;
  for (int threads : {1, 2}) {
    const std::vector<DecodedPredictions> streamed =
        DecodePrimitivesLockstep(m.reservoir, m.predictor, s.test, truth, {}, Parallelism(threads),
                                 &m.phase_readout, &phases, &support);
    EXPECT_EQ(phases, batch_phases);
    ASSERT_EQ(streamed.size(), reference.size());
    entries = 0;
    for (std::size_t i = 0; i < reference.size(); ++i) {
      EXPECT_EQ(streamed[i].arm_bmu, reference[i].arm_bmu) << i;
      EXPECT_EQ(streamed[i].hand_bmu, reference[i].hand_bmu) << i;
      EXPECT_EQ(streamed[i].squared_error, reference[i].squared_error) << i;
      EXPECT_EQ(streamed[i].snap_error, reference[i].snap_error) << i;
      EXPECT_EQ(streamed[i].support_arm_bmu, reference[i].support_arm_bmu) << i;
      EXPECT_EQ(streamed[i].support_hand_bmu, reference[i].support_hand_bmu) << i;
      EXPECT_EQ(streamed[i].support_snap_error, reference[i].support_snap_error) << i;
      ASSERT_EQ(reference[i].support_arm_bmu.size(), reference[i].size());
      entries += reference[i].size();
    }
  }
  // Two shares of the lockstep groups (a data-parallel test pass) give their sequences' entries
  // of the whole pass, the others left empty (phases -1).
  const std::vector<std::vector<int>> members =
      LockstepGroups(s.test, LockstepOptions{}.batch_size);
  std::vector<int> share_of(s.test.size(), -1);
  const std::vector<std::vector<int>> share = {{0, 2, 4, 6}, {1, 3, 5, 7}};
  for (int k = 0; k < 2; ++k) {
    for (int g : share[k]) {
      for (int i : members[g]) share_of[i] = k;
    }
  }
  for (int k = 0; k < 2; ++k) {
    std::vector<std::vector<int>> part_phases;
    const std::vector<DecodedPredictions> part =
        DecodePrimitivesLockstep(m.reservoir, m.predictor, s.test, truth, {}, Parallelism(1),
                                 &m.phase_readout, &part_phases, &support, share[k]);
    ASSERT_EQ(part.size(), reference.size());
    for (std::size_t i = 0; i < reference.size(); ++i) {
      if (share_of[i] == k) {
        EXPECT_EQ(part_phases[i], batch_phases[i]) << i;
        EXPECT_EQ(part[i].arm_bmu, reference[i].arm_bmu) << i;
        EXPECT_EQ(part[i].squared_error, reference[i].squared_error) << i;
        EXPECT_EQ(part[i].support_snap_error, reference[i].support_snap_error) << i;
      } else {
        EXPECT_EQ(part[i].size(), 0u) << i;
        for (int label : part_phases[i]) EXPECT_EQ(label, -1);
      }
    }
  }
  // Every (t, h) with t + h < steps after the warm-up, and the blocks' nearest neurons.
  std::size_t expected = 0;
  for (int i : s.split.test) {
    const int steps = s.encoded[i].steps();
    for (int t = kDefaultWarmupSteps; t < steps; ++t) expected += std::min(3, std::max(0, steps - 1 - t));
  }
  EXPECT_EQ(entries, expected);
  int a = -1, h = -1;
  m.predictor.NearestBmus(batch[0].col(0).data() + m.predictor.target_dims(), &a, &h);
  EXPECT_EQ(reference[0].arm_bmu[1], a);
  EXPECT_EQ(reference[0].hand_bmu[1], h);
  // The support decoder of that block: from the BMUs at t = warm-up, h = 2.
  m.predictor.SupportBmus(batch[0].col(0).data() + m.predictor.target_dims(), 2,
                          (*truth[0].arm_bmu)[kDefaultWarmupSteps],
                          (*truth[0].hand_bmu)[kDefaultWarmupSteps], support, &a, &h);
  EXPECT_EQ(reference[0].support_arm_bmu[1], a);
  EXPECT_EQ(reference[0].support_hand_bmu[1], h);
  const PredictionEvaluation direct =
      EvaluatePrediction(batch, truth, m.predictor, arm_chain, hand_chain, m.phases, {9, 6},
                         kDefaultWarmupSteps, Parallelism(2), &support);
  const PredictionEvaluation decoded = EvaluateDecodedPrediction(
      reference, truth, m.predictor, arm_chain, hand_chain, m.phases, {9, 6}, kDefaultWarmupSteps,
      Parallelism(1));
  // Another readout's baselines are these: taken, not computed again.
  const PredictionEvaluation reused = EvaluateDecodedPrediction(
      reference, truth, m.predictor, arm_chain, hand_chain, m.phases, {9, 6}, kDefaultWarmupSteps,
      Parallelism(1), &direct);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(reused.model[k].rmse, direct.model[k].rmse);
    EXPECT_EQ(reused.persistence[k].rmse, decoded.persistence[k].rmse);
    EXPECT_EQ(reused.markov[k].phase_accuracy, decoded.markov[k].phase_accuracy);
    EXPECT_EQ(direct.persistence[k].hand_top1, decoded.persistence[k].hand_top1);
    EXPECT_EQ(direct.model[k].rmse, decoded.model[k].rmse);
    EXPECT_EQ(direct.model[k].both_top1, decoded.model[k].both_top1);
    EXPECT_EQ(direct.model[k].phase_accuracy, decoded.model[k].phase_accuracy);
    EXPECT_EQ(direct.markov[k].arm_grid_distance, decoded.markov[k].arm_grid_distance);
    // The support variant: the same vector (same RMSE), snapped to a subset of the neurons
    // (never nearer than the nearest of all), scored on the same steps.
    ASSERT_EQ(direct.support.size(), 3u);
    EXPECT_EQ(direct.support[k].rmse, direct.model[k].rmse);
    EXPECT_EQ(direct.support[k].samples, direct.model[k].samples);
    EXPECT_GE(direct.support[k].snap_rmse, direct.model[k].snap_rmse);
    EXPECT_EQ(direct.support[k].arm_change_fraction, direct.model[k].arm_change_fraction);
    EXPECT_EQ(direct.support[k].both_top1, decoded.support[k].both_top1);
    EXPECT_EQ(reused.support[k].phase_accuracy, decoded.support[k].phase_accuracy);
  }
}

TEST(ImaginationTest, ScoresOnHandMadeSequences) {
  const std::vector<int> truth = {3, 3, 4, 4, 5, 6};
  EXPECT_EQ(StepsUntilWrong({3, 3, 4, 5, 5, 6}, truth), 3);
  EXPECT_EQ(StepsUntilWrong(truth, truth), 6);
  EXPECT_EQ(StepsUntilWrong({1, 3, 4, 4, 5, 6}, truth), 0);
  EXPECT_DOUBLE_EQ(InOrderFraction(truth, truth), 1.0);
  EXPECT_DOUBLE_EQ(InOrderFraction({3, 5, 5, 5, 5, 5}, truth), 0.5);   // 3, then 5 (4 skipped)
  EXPECT_DOUBLE_EQ(InOrderFraction({6, 6, 3, 3, 3, 3}, truth), 0.25);  // 6 before 3: only 3
  EXPECT_DOUBLE_EQ(InOrderFraction({3, 4, 3, 5, 3, 6}, truth), 1.0);
}

// Closed loop: the first imagined BMUs are the batch prediction (h = 1) at the last observed
// step; the rollout spans the rest of the trial and is deterministic.
TEST(ImaginationTest, ClosedLoopStartsFromTheBatchPrediction) {
  const Data s = MakeData(60);
  const Trained m = Train(s, 2);
  const Chains chains = TrainingChains(s, 1);
  const MarkovChain& arm_chain = chains.arm;
  const MarkovChain& hand_chain = chains.hand;
  const int trial = s.split.test[0];
  const EncodedTrial& e = s.encoded[trial];
  const int prefix = kDefaultWarmupSteps + 4;
  const Imagination a = Imagine(m.reservoir, m.predictor, m.phases, arm_chain, hand_chain,
                                s.inputs[trial], e.arm_bmu, e.hand_bmu, e.phase, prefix);
  const Imagination b = Imagine(m.reservoir, m.predictor, m.phases, arm_chain, hand_chain,
                                s.inputs[trial], e.arm_bmu, e.hand_bmu, e.phase, prefix);
  ASSERT_EQ(static_cast<int>(a.esn.phase.size()), e.steps() - prefix);
  EXPECT_EQ(a.esn.arm_bmu, b.esn.arm_bmu);
  EXPECT_EQ(a.markov.phase, b.markov.phase);
  const std::vector<MatrixXf> batch =
      PredictPrimitivesLockstep(m.reservoir, m.predictor, s.test, {}, Parallelism(1));
  int arm_bmu = 0, hand_bmu = 0;
  m.predictor.NearestBmus(batch[0].col(prefix - 1 - kDefaultWarmupSteps).data(), &arm_bmu,
                          &hand_bmu);
  EXPECT_EQ(a.esn.arm_bmu[0], arm_bmu);
  EXPECT_EQ(a.esn.hand_bmu[0], hand_bmu);
  EXPECT_EQ(a.markov.arm_bmu[0], arm_chain.Next(e.arm_bmu[prefix - 1]));
  EXPECT_TRUE(a.esn_support.phase.empty());
  // The support decoder's loop: its first step is the support decoder of the same column from
  // the last observed BMUs, then each step is among the neurons the chain reaches in one step
  // from the loop's previous BMUs; the nearest-neuron loop is unchanged beside it.
  const TransitionSupport support{&arm_chain, &hand_chain};
  const Imagination c = Imagine(m.reservoir, m.predictor, m.phases, arm_chain, hand_chain,
                                s.inputs[trial], e.arm_bmu, e.hand_bmu, e.phase, prefix, &support);
  EXPECT_EQ(c.esn.arm_bmu, a.esn.arm_bmu);
  EXPECT_EQ(c.esn.phase, a.esn.phase);
  ASSERT_EQ(c.esn_support.arm_bmu.size(), a.esn.arm_bmu.size());
  m.predictor.SupportBmus(batch[0].col(prefix - 1 - kDefaultWarmupSteps).data(), 1,
                          e.arm_bmu[prefix - 1], e.hand_bmu[prefix - 1], support, &arm_bmu,
                          &hand_bmu);
  EXPECT_EQ(c.esn_support.arm_bmu[0], arm_bmu);
  EXPECT_EQ(c.esn_support.hand_bmu[0], hand_bmu);
  for (std::size_t k = 1; k < c.esn_support.arm_bmu.size(); ++k) {
    const int from = c.esn_support.arm_bmu[k - 1], to = c.esn_support.arm_bmu[k];
    const std::span<const int> reach = arm_chain.Reachable(from, 1);
    EXPECT_TRUE(to == from || std::find(reach.begin(), reach.end(), to) != reach.end()) << k;
  }
  EXPECT_GE(a.esn.in_order_fraction, 0.0);
  EXPECT_LE(a.esn.in_order_fraction, 1.0);
  EXPECT_THROW(Imagine(m.reservoir, m.predictor, m.phases, arm_chain, hand_chain, s.inputs[trial],
                       e.arm_bmu, e.hand_bmu, e.phase, e.steps()),
               InputError);
}

// The batched imagination equals one trial at a time bit for bit, for batch sizes that
// use the dense (< 8 columns) and the sparse product, on 1 and 2 threads.
bool SameBits(const MatrixXd& a, const MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// The lower triangles (what a solve reads of X^T X).
bool SameLowerBits(const MatrixXd& a, const MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    if (std::memcmp(a.col(j).data() + j, b.col(j).data() + j, sizeof(double) * (a.rows() - j))) {
      return false;
    }
  }
  return true;
}

// Inputs computed from the encoded steps where the passes read them (EncodedInputColumns)
// give every pass the bits of the stored BuildInputs matrices: the training sums of both
// readouts (which read u(t + h) ahead as targets), the decoded test pass and the
// imagination's loops.
TEST(PrimitivePredictionTest, InputsComputedWhereReadGiveTheBitsOfStoredInputs) {
  const Data s = MakeData(40);
  const Trained m = Train(s, 3);
  std::vector<EncodedInputColumns> columns;
  for (const EncodedTrial& e : s.encoded) columns.emplace_back(s.encoder, e, Context::kAll);
  for (std::size_t i = 0; i < s.encoded.size(); ++i) {
    ASSERT_EQ(columns[i].rows(), s.inputs[i].rows());
    ASSERT_EQ(columns[i].steps(), s.inputs[i].cols());
  }
  auto refs = [&](const std::vector<int>& ids, bool computed) {
    std::vector<SequenceRef> out;
    for (int i : ids) {
      out.push_back(computed ? SequenceRef{nullptr, &s.encoded[i].phase, &columns[i]}
                             : SequenceRef{&s.inputs[i], &s.encoded[i].phase});
    }
    return out;
  };
  LockstepOptions options;
  options.batch_size = 4;
  const PredictionTargets targets{s.encoder.bmu_dims(), 3, true};
  TrainingStatistics stored = CollectTrainingStatistics(
      m.reservoir, refs(s.split.train, false), kPhaseCount, true, targets, options, Parallelism(2));
  TrainingStatistics computed = CollectTrainingStatistics(
      m.reservoir, refs(s.split.train, true), kPhaseCount, true, targets, options, Parallelism(2));
  EXPECT_TRUE(SameLowerBits(stored.phase.xtx_lower(), computed.phase.xtx_lower()));
  EXPECT_TRUE(SameBits(stored.phase.xty(), computed.phase.xty()));
  const RidgeAccumulator a = stored.PredictionEquations(), b = computed.PredictionEquations();
  EXPECT_TRUE(SameLowerBits(a.xtx_lower(), b.xtx_lower()));
  EXPECT_TRUE(SameBits(a.xty(), b.xty()));

  const Chains chains = TrainingChains(s, 3);
  const TransitionSupport support{&chains.arm, &chains.hand};
  std::vector<std::vector<int>> phases_stored, phases_computed;
  const std::vector<DecodedPredictions> d_stored =
      DecodePrimitivesLockstep(m.reservoir, m.predictor, refs(s.split.test, false), TestTruth(s),
                               options, Parallelism(2), &m.phase_readout, &phases_stored, &support);
  const std::vector<DecodedPredictions> d_computed = DecodePrimitivesLockstep(
      m.reservoir, m.predictor, refs(s.split.test, true), TestTruth(s), options, Parallelism(2),
      &m.phase_readout, &phases_computed, &support);
  EXPECT_EQ(phases_stored, phases_computed);
  ASSERT_EQ(d_stored.size(), d_computed.size());
  for (std::size_t k = 0; k < d_stored.size(); ++k) {
    EXPECT_EQ(d_stored[k].arm_bmu, d_computed[k].arm_bmu) << k;
    EXPECT_EQ(d_stored[k].hand_bmu, d_computed[k].hand_bmu) << k;
    EXPECT_EQ(d_stored[k].squared_error, d_computed[k].squared_error) << k;
    EXPECT_EQ(d_stored[k].support_arm_bmu, d_computed[k].support_arm_bmu) << k;
  }

  const int prefix = kDefaultWarmupSteps + 2;
  std::vector<ImaginationTrial> stored_trials, computed_trials;
  const std::vector<SequenceRef> test_stored = refs(s.split.test, false);
  const std::vector<SequenceRef> test_computed = refs(s.split.test, true);
  for (std::size_t k = 0; k < s.split.test.size(); ++k) {
    const EncodedTrial& e = s.encoded[s.split.test[k]];
    if (e.steps() <= prefix) continue;
    stored_trials.push_back({test_stored[k], &e.arm_bmu, &e.hand_bmu, &e.phase});
    computed_trials.push_back({test_computed[k], &e.arm_bmu, &e.hand_bmu, &e.phase});
  }
  ASSERT_GE(stored_trials.size(), 4u);
  const std::vector<Imagination> i_stored =
      ImagineMany(m.reservoir, m.predictor, m.phases, chains.arm, chains.hand, stored_trials,
                  prefix, 3, Parallelism(2), &support);
  const std::vector<Imagination> i_computed =
      ImagineMany(m.reservoir, m.predictor, m.phases, chains.arm, chains.hand, computed_trials,
                  prefix, 3, Parallelism(2), &support);
  ASSERT_EQ(i_stored.size(), i_computed.size());
  for (std::size_t k = 0; k < i_stored.size(); ++k) {
    EXPECT_EQ(i_stored[k].esn.arm_bmu, i_computed[k].esn.arm_bmu) << k;
    EXPECT_EQ(i_stored[k].esn.hand_bmu, i_computed[k].esn.hand_bmu) << k;
    EXPECT_EQ(i_stored[k].esn_support.arm_bmu, i_computed[k].esn_support.arm_bmu) << k;
  }
}

TEST(ImaginationTest, ManyTrialsInLockstepEqualOneAtATime) {
  const Data s = MakeData(60);
  const Trained m = Train(s, 2);
  const Chains chains = TrainingChains(s, 1);
  const MarkovChain& arm_chain = chains.arm;
  const MarkovChain& hand_chain = chains.hand;
  const int prefix = kDefaultWarmupSteps + 3;
  std::vector<ImaginationTrial> trials;
  std::vector<Imagination> single;
  for (int i : s.split.test) {
    const EncodedTrial& e = s.encoded[i];
    if (e.steps() <= prefix) continue;
    trials.push_back({SequenceRef{&s.inputs[i]}, &e.arm_bmu, &e.hand_bmu, &e.phase});
    single.push_back(Imagine(m.reservoir, m.predictor, m.phases, arm_chain, hand_chain,
                             s.inputs[i], e.arm_bmu, e.hand_bmu, e.phase, prefix));
  }
  ASSERT_GE(trials.size(), 9u);
  for (int batch : {3, 16}) {
    for (int threads : {1, 2}) {
      const std::vector<Imagination> many =
          ImagineMany(m.reservoir, m.predictor, m.phases, arm_chain, hand_chain, trials, prefix,
                      batch, Parallelism(threads));
      ASSERT_EQ(many.size(), single.size());
      for (std::size_t k = 0; k < many.size(); ++k) {
        EXPECT_EQ(many[k].esn.arm_bmu, single[k].esn.arm_bmu) << k << " batch " << batch;
        EXPECT_EQ(many[k].esn.hand_bmu, single[k].esn.hand_bmu) << k;
        EXPECT_EQ(many[k].esn.phase, single[k].esn.phase) << k;
        EXPECT_EQ(many[k].markov.phase, single[k].markov.phase) << k;
        EXPECT_EQ(many[k].esn.steps_until_wrong, single[k].esn.steps_until_wrong) << k;
        EXPECT_EQ(many[k].esn.in_order_fraction, single[k].esn.in_order_fraction) << k;
      }
    }
  }
  // With the support decoder's loops as more columns of the same batches.
  const TransitionSupport support{&arm_chain, &hand_chain};
  std::vector<Imagination> single_support;
  for (const ImaginationTrial& t : trials) {
    single_support.push_back(Imagine(m.reservoir, m.predictor, m.phases, arm_chain, hand_chain,
                                     *t.inputs.inputs, *t.arm_bmu, *t.hand_bmu, *t.truth_phase,
                                     prefix, &support));
  }
  int differing = 0;
  for (int batch : {3, 16}) {
    for (int threads : {1, 2}) {
      const std::vector<Imagination> many =
          ImagineMany(m.reservoir, m.predictor, m.phases, arm_chain, hand_chain, trials, prefix,
                      batch, Parallelism(threads), &support);
      ASSERT_EQ(many.size(), single_support.size());
      for (std::size_t k = 0; k < many.size(); ++k) {
        EXPECT_EQ(many[k].esn.arm_bmu, single[k].esn.arm_bmu) << k << " batch " << batch;
        EXPECT_EQ(many[k].esn.steps_until_wrong, single[k].esn.steps_until_wrong) << k;
        EXPECT_EQ(many[k].esn_support.arm_bmu, single_support[k].esn_support.arm_bmu) << k;
        EXPECT_EQ(many[k].esn_support.hand_bmu, single_support[k].esn_support.hand_bmu) << k;
        EXPECT_EQ(many[k].esn_support.phase, single_support[k].esn_support.phase) << k;
        EXPECT_EQ(many[k].esn_support.steps_until_wrong,
                  single_support[k].esn_support.steps_until_wrong)
            << k;
        EXPECT_EQ(many[k].esn_support.in_order_fraction,
                  single_support[k].esn_support.in_order_fraction)
            << k;
        differing += many[k].esn_support.arm_bmu != many[k].esn.arm_bmu;
      }
    }
  }
  EXPECT_GT(differing, 0);  // the two loops are not the same loop
}

}  // namespace
}  // namespace nicobench::esn
