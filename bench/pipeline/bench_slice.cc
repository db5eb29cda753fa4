#include "bench/pipeline/bench_slice.h"

#include <algorithm>

#include "core/common/check.h"

namespace nicobench::pipeline {

Dataset SubsetDataset(const Dataset& dataset, std::span<const std::int64_t> positions) {
  const std::int64_t count = dataset.header.trial_count();
  std::int64_t frames = 0;
  for (const std::int64_t p : positions) {
    NB_THROW_UNLESS(p >= 0 && p < count,
                    "subset: trial position: expected [0, " << count << "), got " << p);
    frames += dataset.header.trials[static_cast<std::size_t>(p)].length;
  }
  Dataset subset;
  subset.header = dataset.header;
  subset.header.trials.clear();
  subset.header.frame_count = frames;
  subset.frames.resize(frames, dataset.frames.cols());
  subset.phases.resize(frames);
  std::int64_t row = 0;
  for (const std::int64_t p : positions) {
    TrialRecord trial = dataset.header.trials[static_cast<std::size_t>(p)];
    subset.frames.middleRows(row, trial.length) =
        dataset.frames.middleRows(trial.start, trial.length);
    subset.phases.segment(row, trial.length) = dataset.phases.segment(trial.start, trial.length);
    trial.start = row;
    row += trial.length;
    subset.header.trials.push_back(trial);
  }
  return subset;
}

std::vector<std::int64_t> FirstTrialOfEachAction(const DatasetHeader& header) {
  std::vector<std::int64_t> first(header.action_names.size(), -1);
  for (std::int64_t t = 0; t < header.trial_count(); ++t) {
    const std::int32_t action = header.trials[static_cast<std::size_t>(t)].action;
    if (action >= 0 && action < static_cast<std::int32_t>(first.size()) && first[action] < 0) {
      first[action] = t;
    }
  }
  std::erase(first, -1);
  return first;
}

BenchSlice MakeBenchSlice(const Dataset& dataset, const FeatureArtifacts& features,
                          const EsnInputs& esn, int trials) {
  const std::int64_t run_trials = dataset.header.trial_count();
  NB_THROW_UNLESS(static_cast<std::int64_t>(esn.trials.size()) == run_trials,
                  "bench slice: expected the ESN steps of every one of the "
                      << run_trials << " trials, got " << esn.trials.size());
  const SomInputs& som = features.som_inputs;
  NB_THROW_UNLESS(som.arm.cols() == som.windows.size(),
                  "bench slice: expected one arm column per SOM window");
  BenchSlice slice;
  slice.run_trials = run_trials;
  slice.trials = trials <= 0 ? run_trials : std::min<std::int64_t>(trials, run_trials);
  std::vector<std::int64_t> positions(static_cast<std::size_t>(slice.trials));
  for (std::int64_t t = 0; t < slice.trials; ++t) positions[static_cast<std::size_t>(t)] = t;
  slice.dataset = SubsetDataset(dataset, positions);

  // Windows.trial is the trial's position in the dataset (windowing.h).
  std::vector<Eigen::Index> kept;
  for (Eigen::Index w = 0; w < som.windows.size(); ++w) {
    if (som.windows.trial[static_cast<std::size_t>(w)] < slice.trials) kept.push_back(w);
  }
  NB_THROW_UNLESS(!kept.empty(),
                  "bench slice: the first " << slice.trials << " trials have no SOM window");
  slice.windows = windowing::SelectWindows(som.windows, kept);
  slice.arm.resize(som.arm.rows(), static_cast<Eigen::Index>(kept.size()));
  for (std::size_t k = 0; k < kept.size(); ++k) {
    slice.arm.col(static_cast<Eigen::Index>(k)) = som.arm.col(kept[k]);
  }

  slice.esn.layout = esn.layout;
  slice.esn.arm = esn.arm;
  slice.esn.hand = esn.hand;
  slice.esn.combined = esn.combined;
  slice.esn.trials.assign(esn.trials.begin(), esn.trials.begin() + slice.trials);
  return slice;
}

}  // namespace nicobench::pipeline
