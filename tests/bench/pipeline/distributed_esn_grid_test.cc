#include "bench/pipeline/distributed_esn_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <numeric>

#include "bench/pipeline/distributed_esn.h"
#include "bench/pipeline/prediction_stage.h"
#include "core/common/check.h"
#include "core/common/label_counts.h"
#include "tests/core/esn/esn_test_data.h"

namespace nicobench::pipeline {
namespace {

// Three runs of different sizes with the four contexts: 12 units of unequal cost, so that
// the assignment gives teams different runs.
EsnGrid ThreeRunGrid() {
  return ParseEsnGrid(nlohmann::json::parse(R"({
      "seed": 4, "batch_size": 8,
      "runs": [{"name": "S", "units": 40, "spectral_radius": 0.9, "leak": 0.5, "lambda": 1e-4},
               {"name": "T", "units": 20, "spectral_radius": 0.8, "leak": 0.3, "lambda": 1e-3},
               {"name": "U", "units": 60, "spectral_radius": 0.95, "leak": 0.4, "lambda": 1e-5}],
      "single_trial_run": "S"})"),
                      "test");
}

template <typename Matrix>
bool SameBits(const Matrix& a, const Matrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(typename Matrix::Scalar) * a.size()) == 0;
}

void ExpectSameRun(const EsnRunResult& a, const EsnRunResult& b) {
  EXPECT_EQ(a.run, b.run);
  EXPECT_EQ(a.context, b.context);
  EXPECT_EQ(a.dims, b.dims);
  EXPECT_EQ(a.train_steps, b.train_steps);
  EXPECT_EQ(a.test_steps, b.test_steps);
  EXPECT_TRUE(SameBits(a.w_res, b.w_res)) << a.run;
  EXPECT_TRUE(SameBits(a.w_in, b.w_in)) << a.run;
  EXPECT_TRUE(SameBits(a.w_out, b.w_out)) << a.run;
  ASSERT_EQ(a.test_predictions.size(), b.test_predictions.size());
  for (std::size_t k = 0; k < a.test_predictions.size(); ++k) {
    EXPECT_EQ(a.test_predictions[k].trial_id, b.test_predictions[k].trial_id);
    EXPECT_EQ(a.test_predictions[k].frame, b.test_predictions[k].frame);
    EXPECT_EQ(a.test_predictions[k].truth, b.test_predictions[k].truth);
    EXPECT_EQ(a.test_predictions[k].predicted, b.test_predictions[k].predicted);
  }
  EXPECT_EQ(a.evaluation.pra, b.evaluation.pra);
  EXPECT_EQ(a.evaluation.confusion, b.evaluation.confusion);
  EXPECT_EQ(a.evaluation.overall_mean_delay, b.evaluation.overall_mean_delay);
}

// The trials as a rank under mpirun holds them (GatherTrialSteps): the features of its
// contiguous share only.
std::vector<esn::RawTrialSteps> FeaturesOfShareOnly(std::vector<esn::RawTrialSteps> trials,
                                                    const Communicator& world) {
  const auto [begin, end] =
      ContiguousRange(static_cast<std::int64_t>(trials.size()), world.rank(), world.size());
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(trials.size()); ++i) {
    if (i >= begin && i < end) continue;
    trials[static_cast<std::size_t>(i)].arm = MatrixXf();
    trials[static_cast<std::size_t>(i)].hand = MatrixXf();
  }
  return trials;
}

// Two runs' prediction readouts beside their recognition ones (horizon 2).
PredictionStatisticsRequest TwoRunPrediction() {
  return {{"S", "U"}, {esn::Context::kNone, esn::Context::kAll}, 2, true, -1.0, {3, 3}};
}

void ExpectSamePrediction(const EsnPredictionResult* a, const EsnPredictionResult* b) {
  ASSERT_EQ(a == nullptr, b == nullptr);
  if (a == nullptr) return;
  EXPECT_EQ(a->readout.units(), b->readout.units());
  EXPECT_EQ(a->readout.inputs(), b->readout.inputs());
  EXPECT_EQ(a->readout.bias(), b->readout.bias());
  EXPECT_TRUE(SameBits(a->readout.w_out(), b->readout.w_out()));
  EXPECT_EQ(a->horizon, b->horizon);
  EXPECT_EQ(a->readout_input, b->readout_input);
  EXPECT_EQ(a->lambda, b->lambda);
  EXPECT_EQ(a->train_samples, b->train_samples);
  // The scores of the decoded test predictions (the model's, the support decoder's and the
  // baselines'), bit for bit.
  const auto same = [](const std::vector<esn::HorizonMetrics>& x,
                       const std::vector<esn::HorizonMetrics>& y) {
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t h = 0; h < x.size(); ++h) {
      EXPECT_EQ(x[h].horizon, y[h].horizon);
      EXPECT_EQ(x[h].samples, y[h].samples);
      const double* dx = &x[h].arm_top1;
      const double* dy = &y[h].arm_top1;
      EXPECT_EQ(std::memcmp(dx, dy, sizeof(double) * 14), 0) << h;  // the 14 doubles
    }
  };
  ASSERT_FALSE(a->evaluation.model.empty());
  ASSERT_FALSE(a->evaluation.support.empty());
  same(a->evaluation.model, b->evaluation.model);
  same(a->evaluation.support, b->evaluation.support);
  same(a->evaluation.persistence, b->evaluation.persistence);
  same(a->evaluation.markov, b->evaluation.markov);
}

TEST(EsnGridOverRanksTest, PackedRunsUnpackToTheSameBits) {
  const esn::testing::SyntheticProblem p = esn::testing::MakeSyntheticProblem(60, 3);
  const EsnGrid grid = ThreeRunGrid();
  const PredictionStatisticsRequest prediction = TwoRunPrediction();
  const EsnStageResult result = RunEsnStage(p.trials, p.arm, p.hand, grid, Parallelism(1), false,
                                            nullptr, nullptr, &prediction);
  ASSERT_EQ(result.runs.size(), 12u);
  int with_prediction = 0;
  std::size_t k = 0;
  for (const EsnRunSpec& spec : grid.runs) {
    for (esn::Context context : grid.contexts) {
      const EsnRunResult& run = result.runs[k++];
      const EsnRunResult back = UnpackEsnRun(PackEsnRun(run), spec, context, kPhaseCount);
      ExpectSameRun(run, back);
      EXPECT_EQ(back.reservoir.units, run.reservoir.units);
      EXPECT_EQ(back.lambda, run.lambda);
      EXPECT_EQ(back.seconds_train, run.seconds_train);
      EXPECT_EQ(back.seconds, run.seconds);
      ExpectSamePrediction(run.prediction.get(), back.prediction.get());
      with_prediction += run.prediction != nullptr;
    }
  }
  EXPECT_EQ(with_prediction, 4);
}

// Under mpirun (ctest mpi.esn_grid.n2, .n3) every rank runs this: whole runs per rank,
// every run over all ranks, and a mixed split, each equal bit for bit to one process on
// rank 0, the prediction readouts and their decoded test outputs included. On one rank
// the stage runs as one process whatever the teams.
TEST(EsnGridOverRanksTest, AnyTeamsGiveRankZeroTheRunsOfOneProcess) {
  const Communicator& world = Communicator::World();
  const esn::testing::SyntheticProblem p = esn::testing::MakeSyntheticProblem(90, 5);
  const EsnGrid grid = ThreeRunGrid();
  const PredictionStatisticsRequest prediction = TwoRunPrediction();
  const EsnStageResult one = RunEsnStage(p.trials, p.arm, p.hand, grid, Parallelism(1), false,
                                         nullptr, nullptr, &prediction);
  // 0: the planned teams; 1: every run over all ranks; on 3 ranks also teams of 1 and 2.
  std::vector<int> team_counts = {0, 1};
  if (world.size() >= 3) team_counts.push_back(world.size() - 1);
  for (int teams : team_counts) {
    const EsnStageResult over = RunEsnStage(p.trials, p.arm, p.hand, grid, Parallelism(1), false,
                                            nullptr, &world, &prediction, teams);
    ASSERT_EQ(over.plan.has_value(), world.distributed());
    if (world.distributed()) {
      EXPECT_EQ(over.plan->automatic, teams == 0);
      if (teams > 0) {
        EXPECT_EQ(over.plan->teams, teams);
      }
      EXPECT_EQ(std::accumulate(over.plan->team_size.begin(), over.plan->team_size.end(), 0),
                world.size());
    }
    if (!world.is_root()) {
      EXPECT_LE(over.runs.size(), one.runs.size());  // its team's runs only
      continue;
    }
    ASSERT_EQ(over.runs.size(), one.runs.size()) << teams;
    // Whole on one rank or split over a team, a unit trains the prediction readout of one
    // process.
    for (std::size_t k = 0; k < one.runs.size(); ++k) {
      ExpectSameRun(one.runs[k], over.runs[k]);
      ExpectSamePrediction(one.runs[k].prediction.get(), over.runs[k].prediction.get());
    }
    ASSERT_TRUE(over.single_trial.present);
    EXPECT_EQ(over.single_trial.ctx_all, one.single_trial.ctx_all);
    EXPECT_EQ(over.single_trial.ctx_no_accuracy, one.single_trial.ctx_no_accuracy);
  }
}

// The prediction stage on the ESN stage's result over the ranks (every rank calls it with its
// own): rank 0 gets the document of one process (the imagination divided over the ranks by
// whole runs, the readouts reused from the units run whole on a rank), the others no runs.
TEST(EsnGridOverRanksTest, PredictionStageOverRanksGivesRankZeroTheResultOfOneProcess) {
  const Communicator& world = Communicator::World();
  const esn::testing::SyntheticProblem p = esn::testing::MakeSyntheticProblem(90, 5);
  const EsnGrid grid = ThreeRunGrid();
  PredictionOptions options;
  options.runs = {"S", "U", "T"};
  options.horizon = 2;
  options.imagine_prefix = 2;
  const PredictionStatisticsRequest request = StatisticsRequestOf(options, {3, 3});
  const EsnInputs inputs{{}, p.trials, p.arm, p.hand, {}};
  const EsnStageResult one_esn =
      RunEsnStage(p.trials, p.arm, p.hand, grid, Parallelism(1), false, nullptr, nullptr, &request);
  const PredictionStageResult one =
      RunPredictionStage(inputs, grid, options, {3, 3}, Parallelism(1), &one_esn);
  // The planned teams (of one rank here) and every run split over all ranks; then every run
  // split, with each rank holding its share's features only, as GatherTrialSteps leaves them.
  for (int pass : {0, 1, 2}) {
    const int teams = pass == 0 ? 0 : 1;
    const EsnInputs held{
        {}, pass == 2 ? FeaturesOfShareOnly(p.trials, world) : p.trials, p.arm, p.hand, {}};
    const EsnStageResult esn = RunEsnStage(held.trials, p.arm, p.hand, grid, Parallelism(1), false,
                                           nullptr, &world, &request, teams);
    const PredictionStageResult over =
        RunPredictionStage(held, grid, options, {3, 3}, Parallelism(1), &esn, &world);
    EXPECT_EQ(over.imagine_communication_bytes > 0, world.distributed());
    if (!world.is_root()) {
      EXPECT_TRUE(over.runs.empty());
      continue;
    }
    auto without_timings = [&](const PredictionStageResult& r) {
      nlohmann::json j = PredictionStageToJson(r, options);
      j.erase("seconds_encode");
      j.erase("seconds_total");
      j.erase("mpi_imagination");
      for (nlohmann::json& run : j["runs"]) {
        for (const char* key :
             {"seconds", "seconds_imagine", "seconds_train", "seconds_test", "seconds_score"}) {
          run.erase(key);
        }
      }
      return j;
    };
    const nlohmann::json a = without_timings(one), b = without_timings(over);
    EXPECT_EQ(a, b);
    ASSERT_EQ(over.runs.size(), 6u);
    for (std::size_t k = 0; k < over.runs.size(); ++k) {
      EXPECT_GT(over.runs[k].imagination.trials, 0) << k;
      EXPECT_TRUE(over.runs[k].from_esn_stage) << k;
      EXPECT_EQ(over.runs[k].imagination.esn_steps_until_wrong,
                one.runs[k].imagination.esn_steps_until_wrong);
    }
  }
}

// Under mpirun each rank encodes its share of the trials (all trials' features on every
// rank, or its share's only) and the encoded steps are gathered: every rank gets the
// encoding of one process, bit for bit, and computes the same inputs from it.
TEST(EsnGridOverRanksTest, SplitEncodingGivesEveryRankTheEncodingOfOneProcess) {
  const Communicator& world = Communicator::World();
  const esn::testing::SyntheticProblem p = esn::testing::MakeSyntheticProblem(37, 6);
  std::vector<int> all(p.trials.size());
  std::iota(all.begin(), all.end(), 0);
  const esn::InputEncoder encoder(p.arm, p.hand, esn::FitDistanceNormaliser(p.trials, all));
  const std::vector<esn::Context> contexts(std::begin(esn::kAllContexts),
                                           std::end(esn::kAllContexts));
  const EncodedTrials one = EncodeTrials(p.trials, encoder, Parallelism(1));
  for (bool share_only : {false, true}) {
    CommunicationVolume volume;
    EncodedTrials over =
        EncodeTrialsOverRanks(share_only ? FeaturesOfShareOnly(p.trials, world) : p.trials, encoder,
                              Parallelism(1), world, &volume);
    EXPECT_EQ(volume.bytes > 0, world.distributed());
    ASSERT_EQ(over.trials.size(), one.trials.size());
    for (std::size_t i = 0; i < one.trials.size(); ++i) {
      const esn::EncodedTrial& a = one.trials[i];
      const esn::EncodedTrial& b = over.trials[i];
      EXPECT_EQ(a.trial_id, b.trial_id);
      EXPECT_EQ(a.action, b.action);
      EXPECT_EQ(a.frame, b.frame);
      EXPECT_EQ(a.phase, b.phase);
      EXPECT_EQ(a.arm_bmu, b.arm_bmu);
      EXPECT_EQ(a.hand_bmu, b.hand_bmu);
      EXPECT_TRUE(SameBits(a.distance, b.distance));
      EXPECT_TRUE(SameBits(a.contact, b.contact));
    }
    // The inputs computed from the gathered steps are one process's.
    for (esn::Context c : contexts) {
      const ContextInputs u(over, encoder, c);
      for (std::size_t i = 0; i < one.trials.size(); ++i) {
        const esn::SequenceRef s = u[static_cast<int>(i)];
        const MatrixXf expected = esn::BuildInputs(encoder, one.trials[i], c);
        ASSERT_EQ(s.rows(), expected.rows());
        ASSERT_EQ(s.steps(), expected.cols());
        MatrixXf got(s.rows(), s.steps());
        for (int t = 0; t < s.steps(); ++t) s.Write(t, got.col(t).data());
        EXPECT_TRUE(SameBits(expected, got)) << i;
        EXPECT_EQ(*s.labels, one.trials[i].phase) << i;
      }
    }
  }
}

}  // namespace
}  // namespace nicobench::pipeline
