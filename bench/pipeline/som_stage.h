// The SOM stage of the pipeline (paper Sec. 3): trains the A-SOM on the arm windows and the
// H-SOM on the hand windows (batch trainer, DefaultSomConfig schedules), evaluates both
// (utilisation, phase/action/grasp purity, QE, TE), runs the A-SOM grid search, and writes
// som.h5 (datasets/som_file.h), som.json and the map figures.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "bench/pipeline/feature_stage.h"
#include "core/common/parallelism.h"
#include "core/metrics/som_metrics.h"
#include "core/som/grid_search.h"
#include "core/som/som_config.h"
#include "core/som/som_trainer.h"

namespace nicobench::pipeline {

struct SomStageOptions {
  int arm_rows = 35, arm_cols = 35;
  int hand_rows = 18, hand_cols = 18;
  int epochs = 10;
  som::Algorithm algorithm = som::Algorithm::kBatch;
  // A-SOM sizes of the grid search (empty: none).
  std::vector<std::pair<int, int>> arm_grid_search;
  std::uint64_t seed = 0;
};

struct TrainedMap {
  std::string name;  // "arm" or "hand"
  som::SomConfig config;
  som::TrainedSom trained;
  metrics::SomReport report;
  double train_seconds = 0.0;
};

struct SomStageResult {
  TrainedMap arm, hand;
  std::vector<som::GridSearchRow> grid_search;
  double grid_search_seconds = 0.0;
};

// @throws InputError for empty inputs or an invalid grid.
SomStageResult RunSomStage(const SomInputs& inputs, const SomStageOptions& options,
                           const Parallelism& parallelism);

// som.json: training configuration, seeds, per-map metrics and history, grid search.
nlohmann::json SomStageToJson(const SomStageResult& result, const SomStageOptions& options);

// Writes `dir`/som.h5 (both maps with their z-score statistics and training windows) and
// `dir`/som.json, atomically.
void WriteSomOutputs(const SomStageResult& result, const SomInputs& inputs, const FeatureSets& sets,
                     const SomStageOptions& options, const nlohmann::json& provenance,
                     const std::filesystem::path& dir);

// The paper's Figs. 2-3 and U-matrices into `figures_dir`: a_som_phase.png,
// h_som_grasp.png, a_som_umatrix.png, h_som_umatrix.png, som_training.png.
void DrawSomFigures(const SomStageResult& result, const std::filesystem::path& figures_dir);

}  // namespace nicobench::pipeline
