// The SOM stage of the pipeline (paper Sec. 3): trains the A-SOM on the arm windows and the
// H-SOM on the hand windows (batch trainer, DefaultSomConfig schedules), evaluates both
// (active share, phase/action/grasp purity, QE, TE), runs the A-SOM grid search, and writes
// som.h5 (datasets/som_file.h), som.json and the map figures. SomStage is the stage object:
// FeatureArtifacts -> SomArtifacts.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bench/pipeline/feature_stage.h"
#include "core/common/parallelism.h"
#include "core/esn/esn_inputs.h"
#include "core/metrics/som_metrics.h"
#include "core/som/bmu_search.h"
#include "core/som/grid_search.h"
#include "core/som/som_config.h"
#include "core/som/som_trainer.h"
#include "datasets/som_file.h"

namespace nicobench::pipeline {

struct SomStageOptions {
  int arm_rows = 35, arm_cols = 35;
  int hand_rows = 18, hand_cols = 18;
  int epochs = 10;
  som::Algorithm algorithm = som::Algorithm::kBatch;
  // A-SOM sizes of the grid search (empty: none).
  std::vector<std::pair<int, int>> arm_grid_search;
  std::uint64_t seed = 0;
  // > 0: also train one "combined" map on the concatenated arm + hand windows (rows: arm
  // features, then hand features, each z-scored with its own set's statistics).
  int combined_rows = 0, combined_cols = 0;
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
  std::optional<TrainedMap> combined;  // when the options ask for it
};

// One map trained as the stage trains it (DefaultSomConfig of the size, the options' epochs,
// algorithm and seed), evaluated on the same samples; train_seconds times the training only.
// `share` (null: this process holds every sample): `samples` and `labels` are this holder's
// part of the windows (som::TrainSom).
TrainedMap TrainSomMap(const std::string& name, ConstRef<MatrixXf> samples, int rows, int cols,
                       const SomStageOptions& options, const metrics::SampleLabels& labels,
                       const Parallelism& parallelism, const SequenceShare* share = nullptr);

// The labels of the SOM windows, for the metrics.
metrics::SampleLabels WindowLabels(const windowing::Windows& windows);

// On inputs held in parts (inputs.share, bench/pipeline/distributed_som.h) every holder
// calls it and gets the result of one process.
// @throws InputError for empty inputs or an invalid grid.
SomStageResult RunSomStage(const SomInputs& inputs, const SomStageOptions& options,
                           const Parallelism& parallelism);

// One map in som.json: size, training configuration, metrics, training time and history.
nlohmann::json TrainedMapJson(const TrainedMap& map);

// One grid-search row: rows, cols, active, the purities, quantization and topographic error.
nlohmann::json GridSearchRowJson(const som::GridSearchRow& row);

// som.json: training configuration, seeds, per-map metrics and history, grid search.
nlohmann::json SomStageToJson(const SomStageResult& result, const SomStageOptions& options);

// Writes `dir`/som.h5 (both maps with their z-score statistics and training windows) and
// `dir`/som.json, atomically, from inputs held whole (over ranks: WriteSomOutputsOverRanks).
void WriteSomOutputs(const SomStageResult& result, const SomInputs& inputs, const FeatureSets& sets,
                     const SomStageOptions& options, const nlohmann::json& provenance,
                     const std::filesystem::path& dir);
// The two halves: the maps as som.h5 stores them, without their windows (which
// datasets::SomFileWriter appends), and `dir`/som.json.
std::vector<datasets::StoredSom> StoredMapsWithoutWindows(const SomStageResult& result,
                                                          const SomInputs& inputs,
                                                          const FeatureSets& sets);
void WriteSomJson(const SomStageResult& result, const SomInputs& inputs, const FeatureSets& sets,
                  const SomStageOptions& options, const nlohmann::json& provenance,
                  const std::filesystem::path& dir);

// A map as the ESN reads it: codebook and the z-score statistics of its training windows.
esn::SomCodebook CodebookOf(const som::SomMap& map, const VectorXd& mean, const VectorXd& stddev);

// What the SOM stage hands to the ESN stage.
struct SomArtifacts {
  SomStageOptions config;
  SomStageResult maps;
  esn::SomCodebook arm_codebook, hand_codebook;
  esn::SomCodebook combined_codebook;  // empty without a combined map

  // `dir`/som.h5 and `dir`/som.json (WriteSomOutputs), atomically; som.h5 reads back with
  // datasets::ReadSomFileMap.
  void Write(const std::filesystem::path& dir, const FeatureArtifacts& features,
             const nlohmann::json& provenance) const;
};

class SomStage {
 public:
  // RunSomStage on the feature stage's windows.
  SomArtifacts Run(const FeatureArtifacts& features, const SomStageOptions& config,
                   const Parallelism& parallelism) const;
};

// The paper's Figs. 2-3 and U-matrices into `figures_dir`: a_som_phase.png,
// h_som_grasp.png, a_som_umatrix.png, h_som_umatrix.png, som_training.png.
void DrawSomFigures(const SomStageResult& result, const std::filesystem::path& figures_dir);

}  // namespace nicobench::pipeline
