// The throughput stage's slice: a subset dataset holds exactly its trials' rows, renumbered;
// the slice keeps the run's windows and ESN steps of its trials, in order, and is the same
// on every call.
#include "bench/pipeline/bench_slice.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/common/check.h"
#include "datasets/schema.h"

namespace nicobench::pipeline {
namespace {

// Trials of 3 + t frames; frame f of trial t holds 100 t + f in every column, phase t % 5.
Dataset MakeDataset(int trials) {
  Dataset data;
  data.header.action_names = {"a", "b", "c"};
  std::int64_t total = 0;
  for (int t = 0; t < trials; ++t) {
    TrialRecord trial;
    trial.index = t;
    trial.action = (t + 1) % 3;
    trial.start = total;
    trial.length = 3 + t;
    total += trial.length;
    data.header.trials.push_back(trial);
  }
  data.header.frame_count = total;
  data.frames.resize(total, kColumnCount);
  data.phases.resize(total);
  for (const TrialRecord& trial : data.header.trials) {
    for (std::int64_t f = 0; f < trial.length; ++f) {
      data.frames.row(trial.start + f).setConstant(static_cast<float>(100 * trial.index + f));
      data.phases(trial.start + f) = static_cast<int>(trial.index % 5);
    }
  }
  return data;
}

TEST(BenchSliceTest, SubsetDatasetHoldsItsTrialsRowsRenumbered) {
  const Dataset data = MakeDataset(6);
  const std::vector<std::int64_t> positions = {4, 1};
  const Dataset subset = SubsetDataset(data, positions);
  ASSERT_EQ(subset.header.trial_count(), 2);
  EXPECT_EQ(subset.header.frame_count, 7 + 4);
  EXPECT_EQ(subset.frames.rows(), 11);
  EXPECT_EQ(subset.header.action_names, data.header.action_names);
  EXPECT_EQ(subset.header.trials[0].index, 4);
  EXPECT_EQ(subset.header.trials[0].start, 0);
  EXPECT_EQ(subset.header.trials[1].index, 1);
  EXPECT_EQ(subset.header.trials[1].start, 7);
  for (std::int64_t k = 0; k < 2; ++k) {
    const TrialRecord& trial = subset.header.trials[static_cast<std::size_t>(k)];
    const auto columns = subset.TrialColumns(k);
    for (std::int64_t f = 0; f < trial.length; ++f) {
      EXPECT_EQ(columns(5, f), static_cast<float>(100 * trial.index + f));
      EXPECT_EQ(subset.phases(trial.start + f), trial.index % 5);
    }
  }
  EXPECT_THROW(SubsetDataset(data, std::vector<std::int64_t>{6}), InputError);
  EXPECT_THROW(SubsetDataset(data, std::vector<std::int64_t>{-1}), InputError);
}

TEST(BenchSliceTest, FirstTrialOfEachActionInActionOrder) {
  const Dataset data = MakeDataset(6);  // actions 1 2 0 1 2 0
  EXPECT_EQ(FirstTrialOfEachAction(data.header), (std::vector<std::int64_t>{2, 0, 1}));
  const Dataset two = MakeDataset(2);  // actions 1 2: action 0 absent
  EXPECT_EQ(FirstTrialOfEachAction(two.header), (std::vector<std::int64_t>{0, 1}));
}

// Windows of the run, out of trial order as stratification leaves them: window w of trial
// w % trials, feature values 10 w + row; one ESN entry per trial.
struct RunArtifacts {
  FeatureArtifacts features;
  EsnInputs esn;
};

RunArtifacts MakeArtifacts(int trials, int windows) {
  RunArtifacts run;
  windowing::Windows& w = run.features.som_inputs.windows;
  w.features.resize(4, windows);
  run.features.som_inputs.arm.resize(2, windows);
  for (int k = 0; k < windows; ++k) {
    w.trial.push_back((7 * k) % trials);
    w.start.push_back(k);
    w.phase.push_back(k % 3);
    w.action.push_back(k % 2);
    w.grasp.push_back(0);
    for (int r = 0; r < 4; ++r) w.features(r, k) = static_cast<float>(10 * k + r);
    for (int r = 0; r < 2; ++r) run.features.som_inputs.arm(r, k) = static_cast<float>(-10 * k - r);
  }
  for (int t = 0; t < trials; ++t) {
    esn::RawTrialSteps steps;
    steps.trial_id = t;
    steps.frame = {0, 1};
    run.esn.trials.push_back(steps);
  }
  return run;
}

TEST(BenchSliceTest, KeepsTheRunsWindowsAndStepsOfTheFirstTrials) {
  const Dataset data = MakeDataset(6);
  const RunArtifacts run = MakeArtifacts(6, 20);
  const BenchSlice slice = MakeBenchSlice(data, run.features, run.esn, 4);
  EXPECT_EQ(slice.trials, 4);
  EXPECT_EQ(slice.run_trials, 6);
  EXPECT_EQ(slice.dataset.header.trial_count(), 4);
  EXPECT_EQ(slice.dataset.header.frame_count, 3 + 4 + 5 + 6);
  ASSERT_EQ(slice.esn.trials.size(), 4u);
  for (int t = 0; t < 4; ++t) EXPECT_EQ(slice.esn.trials[t].trial_id, t);
  // The windows of trials 0..3, in the run's order.
  std::vector<int> expected;
  for (int k = 0; k < 20; ++k) {
    if ((7 * k) % 6 < 4) expected.push_back(k);
  }
  ASSERT_EQ(slice.windows.size(), static_cast<Eigen::Index>(expected.size()));
  ASSERT_EQ(slice.arm.cols(), slice.windows.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const int k = expected[i];
    const auto c = static_cast<Eigen::Index>(i);
    EXPECT_EQ(slice.windows.trial[i], (7 * k) % 6);
    EXPECT_EQ(slice.windows.phase[i], k % 3);
    EXPECT_EQ(slice.windows.features(3, c), static_cast<float>(10 * k + 3));
    EXPECT_EQ(slice.arm(1, c), static_cast<float>(-10 * k - 1));
  }
  // The same slice on every call.
  const BenchSlice again = MakeBenchSlice(data, run.features, run.esn, 4);
  EXPECT_EQ(again.arm, slice.arm);
  EXPECT_EQ(again.windows.trial, slice.windows.trial);
  EXPECT_EQ(again.dataset.frames, slice.dataset.frames);
  EXPECT_EQ(again.dataset.header.trials, slice.dataset.header.trials);
}

TEST(BenchSliceTest, NoLimitOrALargeOneTakesEveryTrial) {
  const Dataset data = MakeDataset(6);
  const RunArtifacts run = MakeArtifacts(6, 20);
  for (const int trials : {0, -3, 6, 100}) {
    const BenchSlice slice = MakeBenchSlice(data, run.features, run.esn, trials);
    EXPECT_EQ(slice.trials, 6) << trials;
    EXPECT_EQ(slice.dataset.frames, data.frames) << trials;
    EXPECT_EQ(slice.arm, run.features.som_inputs.arm) << trials;
  }
}

TEST(BenchSliceTest, MismatchedInputsAreErrors) {
  const Dataset data = MakeDataset(6);
  const RunArtifacts fewer_steps = MakeArtifacts(5, 20);
  EXPECT_THROW(MakeBenchSlice(data, fewer_steps.features, fewer_steps.esn, 3), InputError);
  RunArtifacts no_windows = MakeArtifacts(6, 20);
  for (std::int32_t& t : no_windows.features.som_inputs.windows.trial) t = 5;
  EXPECT_THROW(MakeBenchSlice(data, no_windows.features, no_windows.esn, 2), InputError);
}

}  // namespace
}  // namespace nicobench::pipeline
