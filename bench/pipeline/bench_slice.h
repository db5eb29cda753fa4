// The throughput stage's slice of a run: its first trials, and what each measurement reads
// built from those trials alone, so that a rate is measured without the run's whole frame
// matrix (which reproduce releases before the ESN stage) and in a time that does not grow
// with the run.
//
// Why a prefix: the trial plan (sim/control/trial_plan.cc) gives trial t the action t mod 7
// and cycles each action's 14 objects and 2 grasps, so the first 196 k trials hold every
// action, object and grasp equally often.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "bench/pipeline/esn_stage.h"
#include "bench/pipeline/feature_stage.h"
#include "core/common/eigen_types.h"
#include "core/windowing/windowing.h"
#include "datasets/dataset_io.h"

namespace nicobench::pipeline {

struct BenchSlice {
  std::int64_t trials = 0;      // the run's trials at positions [0, trials)
  std::int64_t run_trials = 0;  // the run's trial count
  Dataset dataset;              // those trials' frames, phases and trial records
  windowing::Windows windows;   // the run's (stratified) SOM windows of those trials
  MatrixXf arm;                 // their z-scored arm rows, as the run's SOM inputs have them
  EsnInputs esn;                // their ESN steps, with the run's layout and codebooks
};

// The trials at `positions` (into dataset.header.trials, each once, any order) as a dataset
// of their own: their frames and phases in that order, their trial records with `start`
// renumbered, frame_count their sum; the rest of the header as it is.
// @throws InputError for a position outside the trial table.
Dataset SubsetDataset(const Dataset& dataset, std::span<const std::int64_t> positions);

// Positions of the first trial of each action present, in action order (the contact
// sheets' trials).
std::vector<std::int64_t> FirstTrialOfEachAction(const DatasetHeader& header);

// The slice of the run's first min(trials, T) trials; `trials` <= 0 takes every trial (the
// full size, for a comparison). `esn` must hold one entry per trial of `dataset`, in order
// (MakeEsnInputs).
// @throws InputError when the inputs do not belong together.
BenchSlice MakeBenchSlice(const Dataset& dataset, const FeatureArtifacts& features,
                          const EsnInputs& esn, int trials);

}  // namespace nicobench::pipeline
