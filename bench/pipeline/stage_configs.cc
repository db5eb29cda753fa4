#include "bench/pipeline/stage_configs.h"

namespace nicobench::pipeline {

FeatureStageConfig FeatureStageConfigOf(const ReproduceConfig& config) {
  return FeatureStageConfig{
      config.tau, {config.window_length, config.window_stride}, config.seed,
      ParseFeatureSelectionMode(config.feature_selection, "features.selection")};
}

SomStageOptions SomStageConfigOf(const ReproduceConfig& config) {
  SomStageOptions options;
  options.arm_rows = config.arm_grid.rows;
  options.arm_cols = config.arm_grid.cols;
  options.hand_rows = config.hand_grid.rows;
  options.hand_cols = config.hand_grid.cols;
  options.epochs = config.som_epochs;
  options.seed = config.seed;
  for (const SomGridSpec& g : config.arm_grid_search) {
    options.arm_grid_search.emplace_back(g.rows, g.cols);
  }
  return options;
}

EsnGrid EsnGridOf(const ReproduceConfig& config) {
  EsnGrid grid = LoadEsnGrid(config.esn_grid);
  ReseedEsnGrid(grid, config.seed);
  return grid;
}

BenchArtifacts PrepareBenchArtifacts(const Dataset& dataset, const ReproduceConfig& config,
                                     const Parallelism& parallelism) {
  FeatureArtifacts features =
      FeatureStage().Run(dataset, FeatureStageConfigOf(config), parallelism);
  SomStageOptions som_config = SomStageConfigOf(config);
  som_config.arm_grid_search.clear();
  SomArtifacts som = SomStage().Run(features, som_config, parallelism);
  EsnGrid grid = EsnGridOf(config);
  EsnInputs esn = MakeEsnInputs(dataset, features.sets, som, grid.stride);
  return BenchArtifacts{std::move(features), std::move(som), std::move(esn), std::move(grid)};
}

StageBenchInputs StageBenchInputsOf(const BenchSlice& slice, const FeatureArtifacts& features,
                                    const SomArtifacts& som, const EsnGrid& grid,
                                    const ReproduceConfig& config) {
  StageBenchInputs in;
  in.slice = &slice;
  in.features = &features;
  in.som = &som;
  in.grid = grid;
  in.seed = config.seed;
  in.snapshot_camera = config.snapshot_camera;
  in.snapshot_width = config.snapshot_width;
  in.snapshot_height = config.snapshot_height;
  return in;
}

}  // namespace nicobench::pipeline
