#include "core/esn/successor_readout.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <vector>

#include "core/common/check.h"
#include "core/common/random.h"
#include "tests/core/esn/esn_test_data.h"

namespace nicobench::esn {
namespace {

// Random samples s [F], current BMUs and their H successors.
struct Samples {
  MatrixXf s;                          // [F x n]
  std::vector<int> current;            // [n]
  std::vector<std::vector<int>> next;  // [n][H]
};

Samples RandomSamples(int features, int neurons, int horizon, int n, std::uint64_t seed) {
  Rng rng(seed, 3);
  Samples out{MatrixXf(features, n), std::vector<int>(n), {}};
  for (int k = 0; k < out.s.size(); ++k) out.s.data()[k] = static_cast<float>(rng.Normal());
  for (int i = 0; i < n; ++i) {
    out.current[i] = static_cast<int>(rng.UniformInt(neurons));
    std::vector<int> next(horizon);
    for (int& b : next) b = static_cast<int>(rng.UniformInt(neurons));
    out.next.push_back(next);
  }
  return out;
}

// The file comment's normal equations solved whole: features [s; 1; e(current)], targets the
// H stacked one-hot codes, in double.
MatrixXd DirectSolution(const Samples& d, int neurons, int horizon, double lambda) {
  const int features = static_cast<int>(d.s.rows()) + 1 + neurons;
  MatrixXd x = MatrixXd::Zero(features, d.s.cols());
  MatrixXd y = MatrixXd::Zero(static_cast<Eigen::Index>(horizon) * neurons, d.s.cols());
  for (Eigen::Index i = 0; i < d.s.cols(); ++i) {
    x.col(i).head(d.s.rows()) = d.s.col(i).cast<double>();
    x(d.s.rows(), i) = 1.0;
    x(d.s.rows() + 1 + d.current[i], i) = 1.0;
    for (int h = 0; h < horizon; ++h) y(h * neurons + d.next[i][h], i) = 1.0;
  }
  MatrixXd a = x * x.transpose();
  a.diagonal().array() += lambda;
  return a.llt().solve(x * y.transpose());
}

TEST(SuccessorReadoutTest, EliminatingTheOneHotBlockSolvesTheFullNormalEquations) {
  const int units = 5, inputs = 2, neurons = 6, horizon = 3;
  const Samples d = RandomSamples(units + inputs, neurons, horizon, 400, 11);
  for (double lambda : {1e-3, 0.5}) {
    SuccessorStatistics stats(units + inputs, neurons, horizon);
    for (Eigen::Index i = 0; i < d.s.cols(); ++i) {
      stats.Add(d.s.col(i).data(), d.current[i], d.next[i].data());
    }
    const SuccessorStatistics::Solution solution = stats.Solve(units, lambda);
    const MatrixXd direct = DirectSolution(d, neurons, horizon, lambda);
    const int f = units + inputs + 1;
    // X^T X is summed in float blocks (kMixed), hence the tolerance.
    EXPECT_LT((solution.state.w_out() - direct.topRows(f)).cwiseAbs().maxCoeff(), 1e-4)
        << "lambda " << lambda;
    EXPECT_LT((solution.current.transpose().cast<double>() - direct.bottomRows(neurons))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-4)
        << "lambda " << lambda;
  }
}

// A state column in the reservoir layout (reservoir.h) holding x, the bias 1 and u.
std::vector<float> Column(int units, const float* x, int inputs, const float* u) {
  const int padded = (units + 7) / 8 * 8;
  std::vector<float> z(padded + 8 + inputs, 0.0f);
  std::copy_n(x, units, z.data());
  z[padded] = 1.0f;
  std::copy_n(u, inputs, z.data() + padded + 8);
  return z;
}

// The scores of one state column: W_s^T s plus the current BMU's row of W_e.
VectorXd Fitted(const SuccessorStatistics::Solution& map, const std::vector<float>& z,
                int current) {
  std::vector<float> scores(map.state.padded_classes());
  map.state.Outputs(z.data(), static_cast<int>(z.size()), 1, scores.data());
  VectorXd out(map.current.rows());
  for (Eigen::Index k = 0; k < out.size(); ++k) out[k] = scores[k] + map.current(k, current);
  return out;
}

TEST(SuccessorReadoutTest, WithoutStateFeaturesItPredictsTheMostFrequentLagHSuccessor) {
  // Neurons 0..3 along one hand-made sequence: 0 is followed by 1 three times and by 2 and 0
  // once each; two steps after 0 comes 3 three times and 0 and 1 once each.
  const std::vector<int> sequence = {0, 1, 3, 0, 1, 3, 0, 2, 0, 0, 1, 3, 2, 1, 3, 2};
  const int horizon = 2, neurons = 4, units = 1;
  SuccessorStatistics arm(units, neurons, horizon), hand(units, neurons, horizon);
  std::vector<std::vector<int>> counts(horizon, std::vector<int>(neurons * neurons, 0));
  const float zero = 0.0f;
  for (std::size_t t = 0; t + horizon < sequence.size(); ++t) {
    const int next[2] = {sequence[t + 1], sequence[t + 2]};
    arm.Add(&zero, sequence[t], next);
    hand.Add(&zero, sequence[t], next);
    for (int h = 0; h < horizon; ++h) ++counts[h][sequence[t] * neurons + next[h]];
  }
  const SuccessorReadout readout(arm.Solve(units, 1e-6), hand.Solve(units, 1e-6), horizon);
  const std::vector<float> z = Column(units, &zero, 0, nullptr);
  for (int now = 0; now < neurons; ++now) {
    int predicted_arm[2], predicted_hand[2];
    readout.Predict(z.data(), static_cast<int>(z.size()), 1, &now, &now, predicted_arm,
                    predicted_hand);
    for (int h = 0; h < horizon; ++h) {
      int most = 0, ties = 0;
      for (int j = 1; j < neurons; ++j) {
        const int c = counts[h][now * neurons + j], best = counts[h][now * neurons + most];
        if (c > best) {
          most = j;
          ties = 0;
        } else if (c == best) {
          ++ties;
        }
      }
      if (ties > 0) continue;  // equal frequencies: either argmax is right
      EXPECT_EQ(predicted_arm[h], most) << "current " << now << ", h " << h + 1;
      EXPECT_EQ(predicted_hand[h], most) << "current " << now << ", h " << h + 1;
    }
  }
  // The hand-made counts: after 0, 1 at h = 1 and 3 at h = 2.
  int predicted_arm[2], predicted_hand[2];
  const int now = 0;
  readout.Predict(z.data(), static_cast<int>(z.size()), 1, &now, &now, predicted_arm,
                  predicted_hand);
  EXPECT_EQ(predicted_arm[0], 1);
  EXPECT_EQ(predicted_arm[1], 3);
}

struct Trials {
  testing::LabelledSequences sequences;
  std::vector<std::vector<int>> arm, hand;
  std::vector<SuccessorTrial> trials;
};

Trials MakeTrials(int count, int dims, int arm_neurons, int hand_neurons, std::uint64_t seed) {
  Trials t;
  t.sequences = testing::MakeLabelledSequences(count, dims, seed, 40, {{2, 0}, {3, 3}, {5, 6}});
  Rng rng(seed, 5);
  for (const MatrixXf& u : t.sequences.inputs) {
    std::vector<int> arm(u.cols()), hand(u.cols());
    // Slowly moving BMUs, so that the chains have structure.
    int a = static_cast<int>(rng.UniformInt(arm_neurons)), b = 0;
    for (Eigen::Index k = 0; k < u.cols(); ++k) {
      if (rng.UniformInt(3) == 0) a = (a + 1) % arm_neurons;
      if (rng.UniformInt(2) == 0) b = static_cast<int>(rng.UniformInt(hand_neurons));
      arm[k] = a;
      hand[k] = b;
    }
    t.arm.push_back(std::move(arm));
    t.hand.push_back(std::move(hand));
  }
  for (std::size_t i = 0; i < t.arm.size(); ++i) {
    t.trials.push_back({t.sequences.refs[i], &t.arm[i], &t.hand[i]});
  }
  return t;
}

// The baseline chain of one map, counted on the trials' BMU sequences.
MarkovChain ChainOf(const std::vector<std::vector<int>>& bmus, int neurons, int horizon) {
  std::vector<const std::vector<int>*> sequences;
  for (const std::vector<int>& b : bmus) sequences.push_back(&b);
  return MarkovChain(sequences, neurons, horizon);
}

Reservoir MakeReservoir(int units, int dims) {
  ReservoirConfig c;
  c.units = units;
  c.spectral_radius = 0.9;
  c.leak = 0.5;
  c.connectivity = 0.2;
  c.seed = 4;
  return Reservoir::Create(c, dims);
}

TEST(SuccessorReadoutTest, TheLockstepPassGivesTheSumsOfTrialsSteppedAlone) {
  const int dims = 3, arm_neurons = 7, hand_neurons = 4, horizon = 3, units = 12;
  const Trials t = MakeTrials(90, dims, arm_neurons, hand_neurons, 21);
  const Reservoir reservoir = MakeReservoir(units, dims);
  LockstepOptions options;
  options.batch_size = 8;
  const SuccessorReadout lockstep = TrainSuccessorReadout(
      reservoir, t.trials, arm_neurons, hand_neurons, horizon, 1e-3, options, Parallelism(2));
  SuccessorStatistics arm(units + dims, arm_neurons, horizon),
      hand(units + dims, hand_neurons, horizon);
  std::vector<float> s(units + dims);
  for (std::size_t i = 0; i < t.trials.size(); ++i) {
    const MatrixXf& u = t.sequences.inputs[i];
    const MatrixXf x = StatesStepByStep(reservoir, u);
    for (int step = options.warmup_steps; step + horizon < u.cols(); ++step) {
      std::copy_n(x.col(step).data(), units, s.data());
      std::copy_n(u.col(step).data(), dims, s.data() + units);
      std::vector<int> a, b;
      for (int h = 1; h <= horizon; ++h) {
        a.push_back(t.arm[i][step + h]);
        b.push_back(t.hand[i][step + h]);
      }
      arm.Add(s.data(), t.arm[i][step], a.data());
      hand.Add(s.data(), t.hand[i][step], b.data());
    }
  }
  const SuccessorStatistics::Solution direct_arm = arm.Solve(units, 1e-3);
  const SuccessorStatistics::Solution direct_hand = hand.Solve(units, 1e-3);
  // The same samples summed in another order. The weights of the bias and the one-hot block
  // are collinear up to lambda, so the fitted scores are compared, not the weights.
  double worst = 0.0;
  for (std::size_t i = 0; i < t.trials.size(); ++i) {
    const MatrixXf& u = t.sequences.inputs[i];
    const MatrixXf x = StatesStepByStep(reservoir, u);
    for (int step = 0; step < u.cols(); ++step) {
      const std::vector<float> z = Column(units, x.col(step).data(), dims, u.col(step).data());
      worst = std::max(
          worst, (Fitted(lockstep.arm(), z, t.arm[i][step]) - Fitted(direct_arm, z, t.arm[i][step]))
                     .cwiseAbs()
                     .maxCoeff());
      worst = std::max(worst, (Fitted(lockstep.hand(), z, t.hand[i][step]) -
                               Fitted(direct_hand, z, t.hand[i][step]))
                                  .cwiseAbs()
                                  .maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(SuccessorReadoutTest, TrainingAndScoringGiveTheSameBitsOnOneAndTwoThreads) {
  const int dims = 3, arm_neurons = 9, hand_neurons = 5, horizon = 2, units = 16;
  const Trials train = MakeTrials(80, dims, arm_neurons, hand_neurons, 31);
  const Trials test = MakeTrials(40, dims, arm_neurons, hand_neurons, 32);
  const Reservoir reservoir = MakeReservoir(units, dims);
  LockstepOptions options;
  options.batch_size = 4;
  const MarkovChain arm_chain = ChainOf(train.arm, arm_neurons, horizon);
  const MarkovChain hand_chain = ChainOf(train.hand, hand_neurons, horizon);
  std::vector<std::vector<SuccessorHorizon>> scores;
  std::vector<MatrixXd> weights;
  for (int threads : {1, 2}) {
    const SuccessorReadout readout =
        TrainSuccessorReadout(reservoir, train.trials, arm_neurons, hand_neurons, horizon, 1e-2,
                              options, Parallelism(threads));
    weights.push_back(readout.arm().state.w_out());
    scores.push_back(EvaluateSuccessorReadout(reservoir, readout, test.trials, arm_chain,
                                              hand_chain, options, Parallelism(threads)));
  }
  EXPECT_EQ(weights[0], weights[1]);
  ASSERT_EQ(scores[0].size(), 2u);
  for (int h = 0; h < horizon; ++h) {
    EXPECT_EQ(scores[0][h].samples, scores[1][h].samples);
    EXPECT_EQ(scores[0][h].arm_top1, scores[1][h].arm_top1);
    EXPECT_EQ(scores[0][h].hand_top1, scores[1][h].hand_top1);
    EXPECT_EQ(scores[0][h].markov_arm_top1, scores[1][h].markov_arm_top1);
  }
}

TEST(SuccessorReadoutTest, ScoresEveryStepAndHorizonAsCountedDirectly) {
  const int dims = 2, arm_neurons = 6, hand_neurons = 4, horizon = 3, units = 10;
  const Trials train = MakeTrials(60, dims, arm_neurons, hand_neurons, 41);
  const Trials test = MakeTrials(30, dims, arm_neurons, hand_neurons, 42);
  const Reservoir reservoir = MakeReservoir(units, dims);
  LockstepOptions options;
  options.batch_size = 8;
  const MarkovChain arm_chain = ChainOf(train.arm, arm_neurons, horizon);
  const MarkovChain hand_chain = ChainOf(train.hand, hand_neurons, horizon);
  const SuccessorReadout readout = TrainSuccessorReadout(
      reservoir, train.trials, arm_neurons, hand_neurons, horizon, 1e-2, options, Parallelism(2));
  const std::vector<SuccessorHorizon> scores = EvaluateSuccessorReadout(
      reservoir, readout, test.trials, arm_chain, hand_chain, options, Parallelism(2));
  // Each test trial stepped alone, each column predicted alone.
  std::vector<std::int64_t> n(horizon), arm(horizon), hand(horizon), markov(horizon), stay(horizon);
  for (std::size_t i = 0; i < test.trials.size(); ++i) {
    const MatrixXf& u = test.sequences.inputs[i];
    const MatrixXf x = StatesStepByStep(reservoir, u);
    for (int t = options.warmup_steps; t < u.cols(); ++t) {
      const std::vector<float> z = Column(units, x.col(t).data(), dims, u.col(t).data());
      int a[3], b[3];
      readout.Predict(z.data(), static_cast<int>(z.size()), 1, &test.arm[i][t], &test.hand[i][t], a,
                      b);
      for (int h = 1; h <= horizon && t + h < u.cols(); ++h) {
        ++n[h - 1];
        arm[h - 1] += a[h - 1] == test.arm[i][t + h];
        hand[h - 1] += b[h - 1] == test.hand[i][t + h];
        markov[h - 1] += arm_chain.Predict(test.arm[i][t], h) == test.arm[i][t + h];
        stay[h - 1] += test.arm[i][t] == test.arm[i][t + h];
      }
    }
  }
  for (int h = 0; h < horizon; ++h) {
    ASSERT_GT(n[h], 0);
    EXPECT_EQ(scores[h].horizon, h + 1);
    EXPECT_EQ(scores[h].samples, n[h]);
    EXPECT_DOUBLE_EQ(scores[h].arm_top1, static_cast<double>(arm[h]) / n[h]);
    EXPECT_DOUBLE_EQ(scores[h].hand_top1, static_cast<double>(hand[h]) / n[h]);
    EXPECT_DOUBLE_EQ(scores[h].markov_arm_top1, static_cast<double>(markov[h]) / n[h]);
    EXPECT_DOUBLE_EQ(scores[h].persistence_arm_top1, static_cast<double>(stay[h]) / n[h]);
  }
}

// The ablation: without [x; u] the readout is the table of the most frequent lag-h successor
// of each current BMU, whatever the state column holds.
TEST(SuccessorReadoutTest, WithoutTheStateItIsTheSuccessorTableOfTheTrainingSteps) {
  const int dims = 3, arm_neurons = 6, hand_neurons = 4, horizon = 2, units = 12;
  const Trials t = MakeTrials(120, dims, arm_neurons, hand_neurons, 61);
  const Reservoir reservoir = MakeReservoir(units, dims);
  const LockstepOptions options;
  const SuccessorReadout readout =
      TrainSuccessorReadout(reservoir, t.trials, arm_neurons, hand_neurons, horizon, 1e-6, options,
                            Parallelism(2), /*state=*/false);
  std::vector<std::vector<int>> counts(horizon, std::vector<int>(arm_neurons * arm_neurons, 0));
  for (const std::vector<int>& arm : t.arm) {
    for (int step = options.warmup_steps; step + horizon < static_cast<int>(arm.size()); ++step) {
      for (int h = 1; h <= horizon; ++h) ++counts[h - 1][arm[step] * arm_neurons + arm[step + h]];
    }
  }
  std::vector<float> x(units), u(dims);
  Rng rng(7, 1);
  for (float& v : x) v = static_cast<float>(rng.Normal());
  for (float& v : u) v = static_cast<float>(rng.Normal());
  const std::vector<float> z = Column(units, x.data(), dims, u.data());
  int checked = 0;
  for (int now = 0; now < arm_neurons; ++now) {
    int arm[2], hand[2];
    const int hand_now = 0;
    readout.Predict(z.data(), static_cast<int>(z.size()), 1, &now, &hand_now, arm, hand);
    for (int h = 0; h < horizon; ++h) {
      const int* row = counts[h].data() + now * arm_neurons;
      const int best = *std::max_element(row, row + arm_neurons);
      if (best == 0 || std::count(row, row + arm_neurons, best) > 1) continue;
      EXPECT_EQ(arm[h], std::max_element(row, row + arm_neurons) - row) << now << " h " << h + 1;
      ++checked;
    }
  }
  EXPECT_GE(checked, 6);
}

TEST(SuccessorReadoutTest, BadInputIsAnError) {
  const int dims = 2, units = 8;
  Trials t = MakeTrials(10, dims, 5, 3, 51);
  const Reservoir reservoir = MakeReservoir(units, dims);
  const LockstepOptions options;
  EXPECT_THROW(TrainSuccessorReadout(reservoir, t.trials, 5, 3, 0, 1e-3, options, Parallelism(1)),
               InputError);
  EXPECT_THROW(TrainSuccessorReadout(reservoir, t.trials, 5, 3, 2, -1.0, options, Parallelism(1)),
               InputError);
  // A BMU outside the map.
  EXPECT_THROW(TrainSuccessorReadout(reservoir, t.trials, 4, 3, 2, 1e-3, options, Parallelism(1)),
               InputError);
  // BMUs missing for some steps.
  t.arm[7].pop_back();
  EXPECT_THROW(TrainSuccessorReadout(reservoir, t.trials, 5, 3, 2, 1e-3, options, Parallelism(1)),
               InputError);
}

}  // namespace
}  // namespace nicobench::esn
