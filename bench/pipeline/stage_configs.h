// The stage configurations of one ReproduceConfig, so that `reproduce` and `bench` build
// each stage's configuration the same way, and the artifacts `bench` prepares from them
// when it is given only a dataset.
#pragma once

#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/esn_stage.h"
#include "bench/pipeline/feature_stage.h"
#include "bench/pipeline/reproduce_config.h"
#include "bench/pipeline/som_stage.h"
#include "bench/pipeline/stage_bench.h"

namespace nicobench::pipeline {

FeatureStageConfig FeatureStageConfigOf(const ReproduceConfig& config);
SomStageOptions SomStageConfigOf(const ReproduceConfig& config);
// The grid file of the configuration, its seed replaced by the run seed.
// @throws InputError for an unreadable or invalid grid file.
EsnGrid EsnGridOf(const ReproduceConfig& config);

// The artifacts the measurements run on, made by the stages, untimed, with `config`: the
// SOM grid search is left out (no measurement reads it) and the ESN grid is not trained.
struct BenchArtifacts {
  FeatureArtifacts features;
  SomArtifacts som;
  EsnInputs esn;
  EsnGrid grid;
};
BenchArtifacts PrepareBenchArtifacts(const Dataset& dataset, const ReproduceConfig& config,
                                     const Parallelism& parallelism);

// The measurements' inputs: the slice and the artifacts of one run (kept alive by the
// caller), with the configuration's grid and snapshot settings.
StageBenchInputs StageBenchInputsOf(const BenchSlice& slice, const FeatureArtifacts& features,
                                    const SomArtifacts& som, const EsnGrid& grid,
                                    const ReproduceConfig& config);

}  // namespace nicobench::pipeline
