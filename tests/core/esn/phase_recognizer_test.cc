#include "core/esn/phase_recognizer.h"

#include <gtest/gtest.h>

#include "core/common/check.h"
#include "core/esn/phase_evaluation.h"
#include "core/esn/state_collection.h"
#include "tests/core/esn/esn_test_data.h"

namespace nicobench::esn {
namespace {

struct Trained {
  testing::SyntheticProblem problem;
  InputEncoder encoder;
  std::vector<EncodedTrial> encoded;
  TrialSplit split;
};

Trained Prepare(int trials) {
  testing::SyntheticProblem p = testing::MakeSyntheticProblem(trials, 17);
  std::vector<int> actions;
  for (const RawTrialSteps& t : p.trials) actions.push_back(t.action);
  TrialSplit split = StratifiedSplit(actions, 0.8, 1);
  InputEncoder encoder(p.arm, p.hand, FitDistanceNormaliser(p.trials, split.train));
  std::vector<EncodedTrial> encoded;
  for (const RawTrialSteps& t : p.trials) encoded.push_back(EncodeTrial(encoder, t));
  return {std::move(p), std::move(encoder), std::move(encoded), std::move(split)};
}

struct TrainedRun {
  Reservoir reservoir;
  RidgeReadout readout;
  std::vector<MatrixXf> test_inputs;
  std::vector<SequenceRef> test_refs;
};

TrainedRun Train(const Trained& d, Context context, int threads) {
  ReservoirConfig c;
  c.units = 60;
  c.spectral_radius = 0.9;
  c.leak = 0.5;
  c.seed = 3;
  Reservoir reservoir = Reservoir::Create(c, d.encoder.dims(context));
  std::vector<MatrixXf> train_inputs;
  for (int i : d.split.train) train_inputs.push_back(BuildInputs(d.encoder, d.encoded[i], context));
  std::vector<SequenceRef> train_refs;
  for (std::size_t k = 0; k < d.split.train.size(); ++k) {
    train_refs.push_back({&train_inputs[k], &d.encoded[d.split.train[k]].phase});
  }
  RidgeAccumulator acc =
      CollectRidgeStatistics(reservoir, train_refs, kPhaseCount, true, {}, Parallelism(threads));
  RidgeReadout readout = SolveRidge(acc, 1e-4);
  TrainedRun run{std::move(reservoir), std::move(readout), {}, {}};
  for (int i : d.split.test)
    run.test_inputs.push_back(BuildInputs(d.encoder, d.encoded[i], context));
  for (std::size_t k = 0; k < d.split.test.size(); ++k) {
    run.test_refs.push_back({&run.test_inputs[k], &d.encoded[d.split.test[k]].phase});
  }
  return run;
}

double Pra(const Trained& d, const std::vector<std::vector<int>>& predictions) {
  std::vector<TrialPredictions> scored;
  for (std::size_t k = 0; k < d.split.test.size(); ++k) {
    const EncodedTrial& e = d.encoded[d.split.test[k]];
    TrialPredictions t;
    t.predicted = predictions[k];
    t.truth.assign(e.phase.begin() + kDefaultWarmupSteps, e.phase.end());
    t.frame.assign(e.frame.begin() + kDefaultWarmupSteps, e.frame.end());
    scored.push_back(std::move(t));
  }
  return EvaluatePhases(scored, kPhaseCount).pra;
}

// Fed raw 60 Hz frames (with the 4 frames between steps too), the streaming recogniser
// gives exactly the lockstep batch predictions, for every context.
TEST(PhaseRecognizerTest, StreamingEqualsBatch) {
  const Trained d = Prepare(140);
  for (Context context : kAllContexts) {
    const TrainedRun run = Train(d, context, 1);
    const auto batch =
        PredictLockstep(run.reservoir, run.readout, run.test_refs, {}, Parallelism(2));
    PhaseRecognizer recognizer(run.reservoir, run.readout, d.encoder, context);
    std::int64_t compared = 0;
    for (std::size_t k = 0; k < d.split.test.size(); ++k) {
      const RawTrialSteps& raw = d.problem.trials[d.split.test[k]];
      recognizer.Reset();
      for (int s = 0; s < raw.steps(); ++s) {
        for (int f = 0; f < kDefaultStride; ++f) {  // frames between steps are ignored
          FrameContext ctx{raw.action, raw.distance[s], raw.contact[s]};
          const PhaseEstimate& e =
              recognizer.Push(raw.arm.col(s).data(), raw.hand.col(s).data(), ctx);
          EXPECT_EQ(e.stepped, f == 0);
          EXPECT_EQ(e.step, s);
        }
        if (s >= kDefaultWarmupSteps) {
          ASSERT_EQ(recognizer.estimate().phase, batch[k][s - kDefaultWarmupSteps])
              << ContextName(context) << " trial " << k << " step " << s;
          ++compared;
        }
      }
    }
    EXPECT_GT(compared, 500);
  }
}

// The synthetic task needs memory (phases 3 and 9 share their features); the ESN learns it,
// context helps, and 1 and 2 threads give the same PRA.
TEST(PhaseRecognizerTest, LearnsSyntheticPhasesAndIsThreadIndependent) {
  const Trained d = Prepare(280);
  const TrainedRun one = Train(d, Context::kNone, 1);
  const TrainedRun two = Train(d, Context::kNone, 2);
  const double pra1 =
      Pra(d, PredictLockstep(one.reservoir, one.readout, one.test_refs, {}, Parallelism(1)));
  const double pra2 =
      Pra(d, PredictLockstep(two.reservoir, two.readout, two.test_refs, {}, Parallelism(2)));
  EXPECT_EQ(pra1, pra2);
  EXPECT_GT(pra1, 0.85);
  const TrainedRun all = Train(d, Context::kAll, 2);
  EXPECT_GE(Pra(d, PredictLockstep(all.reservoir, all.readout, all.test_refs, {}, Parallelism(2))),
            pra1 - 0.02);
}

TEST(PhaseRecognizerTest, RejectsMismatchedContext) {
  const Trained d = Prepare(14);
  const TrainedRun run = Train(d, Context::kNone, 1);
  EXPECT_THROW(PhaseRecognizer(run.reservoir, run.readout, d.encoder, Context::kAll), InputError);
  PhaseRecognizer ok(run.reservoir, run.readout, d.encoder, Context::kNone);
  const RawTrialSteps& raw = d.problem.trials[0];
  EXPECT_EQ(ok.estimate().phase, -1);
  ok.Push(raw.arm.col(0).data(), raw.hand.col(0).data(), {});
  EXPECT_GE(ok.estimate().phase, 0);
  EXPECT_FALSE(ok.estimate().warm);
}

}  // namespace
}  // namespace nicobench::esn
