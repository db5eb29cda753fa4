#include "bench/pipeline/esn_stage.h"

#include <gtest/gtest.h>

#include "bench/pipeline/prediction_stage.h"
#include "core/common/check.h"
#include "tests/core/esn/esn_test_data.h"

namespace nicobench::pipeline {
namespace {

EsnGrid SmallGrid() {
  return ParseEsnGrid(nlohmann::json::parse(R"({
      "seed": 4, "batch_size": 16,
      "runs": [{"name": "S", "units": 40, "spectral_radius": 0.9, "leak": 0.5, "lambda": 1e-4},
               {"name": "T", "units": 20, "spectral_radius": 0.8, "leak": 0.3, "lambda": 1e-3}],
      "single_trial_run": "S"})"),
                      "test");
}

// The stage on a synthetic problem: every run x context is scored, counts add up, the
// single-trial analysis is an Eat test trial, and 1 thread, 2 threads (two units side by
// side) and 3 (three) agree exactly, in grid order.
TEST(EsnStageTest, RunsTheGridOnSyntheticTrials) {
  const esn::testing::SyntheticProblem p = esn::testing::MakeSyntheticProblem(140, 9);
  const EsnGrid grid = SmallGrid();
  const EsnStageResult one = RunEsnStage(p.trials, p.arm, p.hand, grid, Parallelism(1), false);
  ASSERT_EQ(one.runs.size(), 8u);
  EXPECT_EQ(one.split.train.size(), 112u);
  std::int64_t expected_test = 0;
  for (int i : one.split.test) expected_test += std::max(0, p.trials[i].steps() - 5);
  for (int threads : {2, 3}) {
    const EsnStageResult more =
        RunEsnStage(p.trials, p.arm, p.hand, grid, Parallelism(threads), false);
    ASSERT_EQ(more.runs.size(), one.runs.size());
    for (std::size_t k = 0; k < one.runs.size(); ++k) {
      EXPECT_EQ(one.runs[k].test_steps, expected_test);
      EXPECT_EQ(more.runs[k].run, one.runs[k].run);
      EXPECT_EQ(more.runs[k].context, one.runs[k].context);
      EXPECT_EQ(more.runs[k].w_out, one.runs[k].w_out) << threads << " " << k;
      EXPECT_EQ(more.runs[k].evaluation.pra, one.runs[k].evaluation.pra);
      EXPECT_GT(one.runs[k].evaluation.pra, 0.5);
      ASSERT_EQ(more.runs[k].test_predictions.size(), one.runs[k].test_predictions.size());
      for (std::size_t t = 0; t < one.runs[k].test_predictions.size(); ++t) {
        EXPECT_EQ(more.runs[k].test_predictions[t].predicted,
                  one.runs[k].test_predictions[t].predicted);
      }
    }
    EXPECT_EQ(more.single_trial.ctx_all, one.single_trial.ctx_all);
    EXPECT_EQ(more.unit_workers, threads);
  }
  EsnGrid one_after_the_other = grid;
  one_after_the_other.units_side_by_side = false;
  const EsnStageResult each_on_both =
      RunEsnStage(p.trials, p.arm, p.hand, one_after_the_other, Parallelism(2), false);
  EXPECT_EQ(each_on_both.unit_workers, 1);
  for (std::size_t k = 0; k < one.runs.size(); ++k) {
    EXPECT_EQ(each_on_both.runs[k].w_out, one.runs[k].w_out) << k;
  }
  EXPECT_EQ(one.runs[3].dims, 4 + 3 + 9);
  const SingleTrialAnalysis& st = one.single_trial;
  ASSERT_TRUE(st.present);
  EXPECT_EQ(p.trials[st.trial_id].action, 1);
  EXPECT_EQ(st.ctx_no.size(), st.truth.size());
  EXPECT_EQ(st.ctx_all.size(), st.truth.size());
  EXPECT_NEAR(st.arm_distribution.row(0).sum(), 1.0, 1e-12);
  const nlohmann::json j = EsnStageToJson(one, grid, {}, 1);
  EXPECT_EQ(j["runs"].size(), 8u);
  EXPECT_EQ(j["runs"][0]["confusion"].size(), 27u);
  EXPECT_EQ(j["single_trial"]["trial"], st.trial_id);
}

// A unit's error side by side is the error one process stops at: the first in grid order.
TEST(EsnStageTest, AnErrorOfAUnitSideBySideIsTheErrorOfOneProcess) {
  const esn::testing::SyntheticProblem p = esn::testing::MakeSyntheticProblem(60, 3);
  EsnGrid grid = SmallGrid();
  grid.runs[1].lambda = -1.0;  // the parser refuses it; the solve names it
  std::string one, two;
  try {
    RunEsnStage(p.trials, p.arm, p.hand, grid, Parallelism(1), false);
  } catch (const InputError& e) {
    one = e.what();
  }
  try {
    RunEsnStage(p.trials, p.arm, p.hand, grid, Parallelism(2), false);
  } catch (const InputError& e) {
    two = e.what();
  }
  EXPECT_NE(one.find("lambda"), std::string::npos) << one;
  EXPECT_EQ(one, two);
}

// The prediction readout trained and run in the ESN stage's passes (only for the runs and
// contexts asked for) leaves its recognition bit-identical, and the prediction stage that
// only scores it gives the readouts and every figure of a prediction stage making its own
// passes; a request for another horizon is trained by the prediction stage itself.
TEST(EsnStageTest, PredictionStatisticsFromTheEsnPassEqualAPassOfTheirOwn) {
  const esn::testing::SyntheticProblem p = esn::testing::MakeSyntheticProblem(140, 9);
  const EsnGrid grid = SmallGrid();
  PredictionOptions options;
  options.runs = {"S"};
  options.contexts = {esn::Context::kNone, esn::Context::kAll};
  options.horizon = 3;
  options.imagine_prefix = 2;
  const PredictionStatisticsRequest request = StatisticsRequestOf(options, {3, 3});
  const EsnStageResult plain = RunEsnStage(p.trials, p.arm, p.hand, grid, Parallelism(1), false);
  const EsnStageResult fused =
      RunEsnStage(p.trials, p.arm, p.hand, grid, Parallelism(2), false, /*combined=*/nullptr,
                  /*ranks=*/nullptr, &request);
  ASSERT_EQ(fused.runs.size(), plain.runs.size());
  int gathered = 0;
  for (std::size_t k = 0; k < fused.runs.size(); ++k) {
    EXPECT_EQ(fused.runs[k].w_out, plain.runs[k].w_out) << k;
    EXPECT_EQ(fused.runs[k].evaluation.pra, plain.runs[k].evaluation.pra) << k;
    const bool wanted = request.Wants(fused.runs[k].run, fused.runs[k].context);
    EXPECT_EQ(fused.runs[k].prediction != nullptr, wanted) << k;
    gathered += wanted;
  }
  EXPECT_EQ(gathered, 2);
  const EsnInputs inputs{{}, p.trials, p.arm, p.hand, {}};
  const PredictionStageResult shared =
      RunPredictionStage(inputs, grid, options, {3, 3}, Parallelism(2), &fused);
  const PredictionStageResult own = RunPredictionStage(inputs, grid, options, {3, 3}, Parallelism(1));
  ASSERT_EQ(shared.runs.size(), 2u);
  ASSERT_EQ(own.runs.size(), 2u);
  // The documents are the same but for the timings.
  auto without_timings = [&](const PredictionStageResult& r) {
    nlohmann::json j = PredictionStageToJson(r, options);
    j.erase("seconds_encode");
    j.erase("seconds_total");
    for (nlohmann::json& run : j["runs"]) {
      for (const char* key : {"seconds", "seconds_imagine", "seconds_train", "seconds_test",
                              "seconds_score", "from_esn_stage"}) {
        run.erase(key);
      }
    }
    return j.dump();
  };
  EXPECT_EQ(without_timings(shared), without_timings(own));
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(shared.runs[k].prediction_w_out, own.runs[k].prediction_w_out) << k;
    EXPECT_EQ(shared.runs[k].phase_w_out, own.runs[k].phase_w_out) << k;
    EXPECT_EQ(shared.runs[k].train_samples, own.runs[k].train_samples);
    EXPECT_EQ(shared.runs[k].seconds_test, 0.0);  // no test pass of its own
    EXPECT_TRUE(shared.runs[k].from_esn_stage);
    EXPECT_FALSE(own.runs[k].from_esn_stage);
    for (int h = 0; h < 3; ++h) {
      EXPECT_EQ(shared.runs[k].evaluation.model[h].both_top1, own.runs[k].evaluation.model[h].both_top1);
      EXPECT_EQ(shared.runs[k].evaluation.model[h].rmse, own.runs[k].evaluation.model[h].rmse);
    }
    ASSERT_EQ(shared.runs[k].test_predictions.size(), own.runs[k].test_predictions.size());
    for (std::size_t i = 0; i < own.runs[k].test_predictions.size(); ++i) {
      EXPECT_EQ(shared.runs[k].test_predictions[i].predicted,
                own.runs[k].test_predictions[i].predicted);
      EXPECT_EQ(shared.runs[k].test_predictions[i].trial_id,
                own.runs[k].test_predictions[i].trial_id);
    }
  }
  PredictionOptions other = options;
  other.horizon = 2;
  const PredictionStageResult retrained =
      RunPredictionStage(inputs, grid, other, {3, 3}, Parallelism(1), &fused);
  const PredictionStageResult retrained_own =
      RunPredictionStage(inputs, grid, other, {3, 3}, Parallelism(1));
  ASSERT_EQ(retrained.runs.size(), 2u);
  EXPECT_GT(retrained.runs[0].seconds_test, 0.0);
  EXPECT_FALSE(retrained.runs[0].from_esn_stage);
  EXPECT_EQ(retrained.runs[0].evaluation.model[1].rmse,
            retrained_own.runs[0].evaluation.model[1].rmse);
  EXPECT_EQ(retrained.runs[0].prediction_w_out, retrained_own.runs[0].prediction_w_out);
}

// The ablations' inputs through the stage: removing the SOM (raw features) keeps the
// d_A + d_H rows, one-hot BMUs give one row per neuron, a single map its own rows; the
// grid file keys name them, and a combined map must be given.
TEST(EsnStageTest, InputAblationsChangeTheInputDimensionAsDocumented) {
  const esn::testing::SyntheticProblem p = esn::testing::MakeSyntheticProblem(70, 9);
  const int da = p.arm.dims(), dh = p.hand.dims();
  struct Case {
    const char* maps;
    const char* som_input;
    int dims;  // ctx-no
  };
  const Case cases[] = {{"both", "raw_features", da + dh},
                        {"both", "bmu_one_hot", p.arm.neurons() + p.hand.neurons()},
                        {"arm", "bmu_weights", da},
                        {"hand", "raw_features", dh}};
  for (const Case& c : cases) {
    nlohmann::json j = nlohmann::json::parse(R"({"seed": 4, "contexts": ["ctx-no", "ctx-all"],
        "runs": [{"name": "S", "units": 20, "spectral_radius": 0.9, "leak": 0.5, "lambda": 1e-4}]})");
    j["maps"] = c.maps;
    j["som_input"] = c.som_input;
    const EsnGrid grid = ParseEsnGrid(j, "test");
    EXPECT_EQ(EsnGridToJson(grid)["som_input"], c.som_input);
    const EsnStageResult r = RunEsnStage(p.trials, p.arm, p.hand, grid, Parallelism(1), false);
    ASSERT_EQ(r.runs.size(), 2u);
    EXPECT_EQ(r.runs[0].dims, c.dims) << c.maps << " " << c.som_input;
    EXPECT_EQ(r.runs[1].dims, c.dims + 9);
    EXPECT_GT(r.runs[1].evaluation.pra, 0.0);
  }
  EXPECT_FALSE(EsnGridToJson(SmallGrid()).contains("maps"));
  EsnGrid combined = SmallGrid();
  combined.input.maps = esn::MapSet::kCombined;
  EXPECT_THROW(RunEsnStage(p.trials, p.arm, p.hand, combined, Parallelism(1), false), InputError);
}

TEST(EsnStageTest, ExtractsSubsampledSteps) {
  MatrixXf frames(4, 12);
  for (int f = 0; f < 12; ++f) frames.col(f) << f, 10 * f, 0.5f, f % 2;
  Eigen::VectorXi phases = Eigen::VectorXi::LinSpaced(12, 0, 11);
  EsnColumnLayout layout{{0}, {1}, 2, 3, {"a"}, {"h"}};
  const auto trials = ExtractTrialSteps(frames, phases, {0, 7}, {7, 5}, {1, 2}, layout, 5);
  ASSERT_EQ(trials.size(), 2u);
  EXPECT_EQ(trials[0].frame, (std::vector<int>{0, 5}));
  EXPECT_EQ(trials[1].phase, (std::vector<int>{7}));
  EXPECT_EQ(trials[0].hand(0, 1), 50.0f);
  EXPECT_EQ(trials[1].contact[0], 1.0f);
  layout.distance = 9;
  EXPECT_THROW(ExtractTrialSteps(frames, phases, {0}, {7}, {1}, layout, 5), InputError);
}

}  // namespace
}  // namespace nicobench::pipeline
